# Tests of segmentation/ (one file per source file).
