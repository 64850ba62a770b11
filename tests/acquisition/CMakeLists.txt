# Tests of acquisition/ (one file per source file).
