#include "tests/testing/servers.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/testing/testing.h"

namespace cadinspect::testing {
namespace fs = std::filesystem;

namespace {

std::string MakeServerDir(const std::string& prefix) {
  std::string pattern = (fs::temp_directory_path() / (prefix + "_XXXXXX")).string();
  const char* dir = mkdtemp(pattern.data());
  return dir ? dir : "";
}

// The newest /usr/lib/postgresql/<version>/bin holding initdb; "" when none.
std::string PostgresBinDir() {
  std::string best;
  int best_version = -1;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("/usr/lib/postgresql", ec)) {
    const std::string bin = entry.path().string() + "/bin";
    const int version = std::atoi(entry.path().filename().c_str());
    if (fs::exists(bin + "/initdb") && version > best_version) best = bin, best_version = version;
  }
  return best;
}

std::string Tail(const std::string& path) {
  const std::string text = ReadFile(path);
  return text.size() > 1500 ? text.substr(text.size() - 1500) : text;
}

}  // namespace

bool ServersRequired() {
  const char* v = std::getenv("CADINSPECT_REQUIRE_SERVERS");
  return v && std::string(v) == "1";
}

int FreeLocalPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  int port = 0;
  if (fd >= 0 && bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  if (fd >= 0) close(fd);
  return port;
}

bool WaitUntil(const std::string& command, double deadline_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(deadline_s);
  for (;;) {
    // In a subshell: RunCommand's "</dev/null" would otherwise feed the last command of a
    // pipeline instead of the pipe.
    if (RunCommand("(" + command + ")").exit_code == 0) return true;
    if (std::chrono::steady_clock::now() > end) return false;
    // The poll interval of a readiness check, not a synchronisation: the condition decides.
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// ----- PostgreSQL ---------------------------------------------------------------------------

std::string PostgresServer::Run(const std::string& command) const {
  return geteuid() == 0 ? "runuser -u postgres -- " + command : command;
}

bool PostgresServer::Start(std::string* why) {
  if (ready_) return true;
  bin_ = PostgresBinDir();
  if (bin_.empty()) return *why = "PostgreSQL is not installed (Debian packages postgresql, libpq-dev)", false;
  if (geteuid() == 0 && RunCommand("id -u postgres").exit_code != 0) {
    return *why = "running as root and there is no 'postgres' user to run the server as", false;
  }
  dir_ = MakeServerDir("cadinspect_pg");
  if (dir_.empty()) return *why = "cannot create a temporary directory for PostgreSQL", false;
  if (geteuid() == 0 && RunCommand("chown postgres " + dir_).exit_code != 0) {
    return *why = "cannot give " + dir_ + " to the postgres user", false;
  }
  const CommandResult init = RunCommand(Run(bin_ + "/initdb -D " + dir_ + "/data -A trust -U postgres --no-sync -E UTF8"));
  if (init.exit_code != 0) return *why = "initdb failed: " + init.out + init.err, false;
  port_ = FreeLocalPort();
  const CommandResult start =
      RunCommand(Run(bin_ + "/pg_ctl -D " + dir_ + "/data -l " + dir_ + "/server.log -W -o \"-p " +
                     std::to_string(port_) + " -k " + dir_ + " -c listen_addresses=127.0.0.1 -c fsync=off\" start"));
  if (start.exit_code != 0) return *why = "pg_ctl start failed: " + start.out + start.err, false;
  started_ = true;
  if (!WaitUntil(bin_ + "/pg_isready -q -h 127.0.0.1 -p " + std::to_string(port_), 60.0)) {
    return *why = "PostgreSQL did not accept connections within 60 s: " + Tail(dir_ + "/server.log"), false;
  }
  ready_ = true;
  return true;
}

bool PostgresServer::CreateDatabase(const std::string& name, std::string* url, std::string* why) {
  const std::string base = "postgresql://postgres@127.0.0.1:" + std::to_string(port_);
  const CommandResult r = RunCommand("psql -q -v ON_ERROR_STOP=1 '" + base + "/postgres' -c 'CREATE DATABASE " + name + "'");
  if (r.exit_code != 0) return *why = "CREATE DATABASE " + name + " failed: " + r.err, false;
  *url = base + "/" + name;
  return true;
}

std::string PostgresServer::Psql(const std::string& name, const std::string& sql) const {
  return RunCommand("psql -At 'postgresql://postgres@127.0.0.1:" + std::to_string(port_) + "/" + name + "' -c \"" +
                    sql + "\"")
      .out;
}

PostgresServer::~PostgresServer() {
  if (started_) RunCommand(Run(bin_ + "/pg_ctl -D " + dir_ + "/data -m immediate -w stop"));
  if (!dir_.empty()) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

// ----- Slurm --------------------------------------------------------------------------------

bool SlurmCluster::Start(std::string* why) {
  for (const char* tool : {"munged", "slurmctld", "slurmd", "sbatch"}) {
    if (RunCommand(std::string("command -v ") + tool).exit_code != 0) {
      return *why = std::string(tool) + " is not installed (Debian packages slurm-wlm, munge)", false;
    }
  }
  if (geteuid() != 0) return *why = "a one-node Slurm cluster here needs root (slurmd runs jobs as their user)", false;
  dir_ = MakeServerDir("cadinspect_slurm");
  if (dir_.empty()) return *why = "cannot create a temporary directory for Slurm", false;
  fs::create_directories(dir_ + "/state");
  fs::create_directories(dir_ + "/spool");
  // munged wants the key readable by its user only.
  if (RunCommand("dd if=/dev/urandom of=" + dir_ + "/munge.key bs=1024 count=1 && chmod 400 " + dir_ + "/munge.key")
          .exit_code != 0) {
    return *why = "cannot write a munge key in " + dir_, false;
  }
  const std::string socket = dir_ + "/munge.sock";
  const CommandResult m = RunCommand("munged --force --socket=" + socket + " --key-file=" + dir_ +
                                     "/munge.key --pid-file=" + dir_ + "/munged.pid --log-file=" + dir_ +
                                     "/munged.log --seed-file=" + dir_ + "/munged.seed");
  if (m.exit_code != 0) return *why = "munged failed: " + m.err + Tail(dir_ + "/munged.log"), false;
  munged_ = true;
  const std::string d = dir_;
  std::ofstream(d + "/slurm.conf") << "ClusterName=cadinspect\nSlurmctldHost=localhost\n"
                                   << "SlurmctldPort=" << FreeLocalPort() << "\nSlurmdPort=" << FreeLocalPort() << "\n"
                                   << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
                                   << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
                                   << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
                                   << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
                                   << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                                   << "SlurmUser=root\nSlurmdUser=root\nReturnToService=2\nMpiDefault=none\n"
                                   << "SchedulerType=sched/builtin\nSelectType=select/cons_tres\n"
                                   << "SelectTypeParameters=CR_Core\nJobAcctGatherType=jobacct_gather/none\n"
                                   << "AccountingStorageType=accounting_storage/none\n"
                                   << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n"
                                   << "PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  const CommandResult ctld = RunCommand(Env() + "slurmctld -f " + d + "/slurm.conf");
  if (ctld.exit_code != 0) return *why = "slurmctld failed: " + ctld.err + Tail(d + "/slurmctld.log"), false;
  started_ = true;
  const CommandResult slurmd = RunCommand(Env() + "slurmd -f " + d + "/slurm.conf -N localhost");
  if (slurmd.exit_code != 0) return *why = "slurmd failed: " + slurmd.err + Tail(d + "/slurmd.log"), false;
  if (!WaitUntil(Env() + "scontrol ping | grep -q UP", 60.0)) {
    return *why = "slurmctld did not answer within 60 s: " + Tail(d + "/slurmctld.log"), false;
  }
  if (!WaitUntil(Env() + "sinfo -h -o %T | grep -qx idle", 60.0)) {
    return *why = "the Slurm node did not become idle within 60 s: " + Tail(d + "/slurmd.log"), false;
  }
  return true;
}

SlurmCluster::~SlurmCluster() {
  if (started_) {
    RunCommand(Env() + "scontrol shutdown");
    // slurmctld and slurmd remove their pid files as they exit.
    WaitUntil("test ! -e " + dir_ + "/slurmctld.pid -a ! -e " + dir_ + "/slurmd.pid", 30.0);
  }
  if (munged_) RunCommand("munged --stop --socket=" + dir_ + "/munge.sock");
  if (!dir_.empty()) {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
}

}  // namespace cadinspect::testing
