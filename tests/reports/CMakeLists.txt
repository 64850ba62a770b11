# Tests of reports/ (one file per source file).
