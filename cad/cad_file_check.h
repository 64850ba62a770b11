#pragma once
// Structural checks of IGES and STEP files before OpenCASCADE reads them. OpenCASCADE reads a
// truncated file without complaint and returns the faces it got, so a file cut at 80 % would
// lose its last faces in silence; these checks find the cut. Text scanning only (no
// OpenCASCADE), linear in the file size, so they run in the calling process.
//
// IGES (IGES 5.3 §2: 80-column records, column 73 names the section S, G, D, P, T in that
// order), when the first record has that fixed form. Errors: no Terminate (T) record (the file
// ends early), a record whose column 73 is no section letter, sections out of order, records
// after the Terminate record, an odd number of directory-entry (D) records, a directory entry
// whose parameter data lies outside the P section. Warning: Terminate counts that disagree
// with the records present.
//
// STEP (ISO 10303-21 clear text). Errors: no ISO-10303-21 start, no END-ISO-10303-21 end (the
// file ends early, also inside a string or a comment), bytes after the end, an instance name
// (#N) defined twice. Warning: references to instance names that are never defined
// (OpenCASCADE drops the entities that use them).

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace cadinspect {

// kInvalidInput "path: line N: ..." on a structural error; warnings (each naming the line)
// are appended to *warnings.
Status CheckIgesStructure(const std::string& path, std::string_view text,
                          std::vector<std::string>* warnings);
Status CheckStepStructure(const std::string& path, std::string_view text,
                          std::vector<std::string>* warnings);

}  // namespace cadinspect
