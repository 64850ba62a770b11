# Tests of cad/ (one file per source file).
