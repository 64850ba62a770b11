# Tests of reports/ (one file per source file).
cadinspect_add_test(reports colour_scale_test SOURCES colour_scale_test.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports histogram_test SOURCES histogram_test.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports render_test SOURCES render_test.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports pdf_report_test SOURCES pdf_report_test.cpp synthetic_result.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports report_images_test SOURCES report_images_test.cpp synthetic_result.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports result_files_test SOURCES result_files_test.cpp synthetic_result.cpp DEPS cadinspect::reports)
cadinspect_add_test(reports qif_results_test SOURCES qif_results_test.cpp synthetic_result.cpp DEPS cadinspect::reports)
add_dependencies(reports_qif_results_test cadinspect)
