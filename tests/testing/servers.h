#pragma once
// Real servers for the tests that need them, started in a temporary directory on local
// ports and stopped when the object goes: a PostgreSQL server and a one-node Slurm cluster
// (slurmctld + slurmd + a private munged). Readiness is waited for by polling the server's
// own readiness check (pg_isready, scontrol ping, sinfo) against a deadline.
//
// In CI (CADINSPECT_REQUIRE_SERVERS=1, which .ci/run exports) a server that cannot start
// fails the test with the reason; elsewhere (a clone without the Debian packages) the test
// is skipped with the reason. Use CADINSPECT_START_OR_SKIP(server).

#include <string>

namespace cadinspect::testing {

// True when tests must not skip for a missing server (CADINSPECT_REQUIRE_SERVERS=1).
bool ServersRequired();

// A port on 127.0.0.1 that was free a moment ago.
int FreeLocalPort();

// Polls command (a shell command) until it exits 0 or deadline_s passes; true when it did.
bool WaitUntil(const std::string& command, double deadline_s);

class PostgresServer {
 public:
  PostgresServer() = default;
  ~PostgresServer();
  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // initdb in a fresh temporary directory and a server on a free port (as the `postgres`
  // user when running as root: the server refuses root). False with *why on failure; true at
  // once when this server already runs.
  bool Start(std::string* why);
  // A new empty database; its URL ("postgresql://postgres@127.0.0.1:PORT/name").
  bool CreateDatabase(const std::string& name, std::string* url, std::string* why);
  // psql -At on database name; the output.
  std::string Psql(const std::string& name, const std::string& sql) const;
  int port() const { return port_; }

 private:
  std::string Run(const std::string& command) const;  // as the server's user
  std::string bin_, dir_;
  int port_ = 0;
  bool started_ = false, ready_ = false;
};

class SlurmCluster {
 public:
  SlurmCluster() = default;
  ~SlurmCluster();
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // munged on a private socket, slurmctld and slurmd (node "localhost", 2 CPUs) from one
  // slurm.conf in a temporary directory, on free ports; waits until the node is idle.
  bool Start(std::string* why);
  // "SLURM_CONF=... " to put before sbatch / squeue / scontrol commands.
  std::string Env() const { return "SLURM_CONF=" + dir_ + "/slurm.conf "; }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  bool munged_ = false, started_ = false;
};

}  // namespace cadinspect::testing

// Starts server; FAIL()s (CI) or GTEST_SKIP()s (elsewhere) with the reason when it cannot.
#define CADINSPECT_START_OR_SKIP(server)                                             \
  do {                                                                               \
    std::string why_not_started;                                                     \
    if (!(server).Start(&why_not_started)) {                                         \
      if (::cadinspect::testing::ServersRequired()) FAIL() << why_not_started;       \
      GTEST_SKIP() << why_not_started << " (CADINSPECT_REQUIRE_SERVERS=1 makes this fail)"; \
    }                                                                                \
  } while (0)
