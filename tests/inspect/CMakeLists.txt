# Tests of inspect/ (one file per source file).
