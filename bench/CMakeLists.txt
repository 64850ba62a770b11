# Benchmarks: built with the project, never run as tests. Figures go to bench/README.md.
