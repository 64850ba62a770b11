# Tests of gui/ (one file per source file).
