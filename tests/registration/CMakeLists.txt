# Tests of registration/ (one file per source file).
