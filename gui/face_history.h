#pragma once
// The viewer's history view: one face's mean deviation over the parts stored in the history
// database, as the SPC individuals and moving-range chart (history/spc_charts.h) with the
// figures and alarms, in a dialog.

#include <string>

class QWidget;

namespace cadinspect {

// Opens the database at location and shows face_id's history in a modeless dialog over
// parent; a message box says why when the database cannot be read or holds too few values.
void ShowFaceHistory(QWidget* parent, const std::string& location, int face_id);

}  // namespace cadinspect
