cadinspect_add_library(NAME reports
  SOURCES
    colour_scale.cpp
    histogram.cpp
    pdf_canvas.cpp
    pdf_face_pages.cpp
    pdf_report.cpp
    pdf_summary_pages.cpp
    qif_results.cpp
    render.cpp
    report_images.cpp
    result_files.cpp
  PUBLIC_DEPS cadinspect::inspect
  PRIVATE_DEPS opencv_core opencv_imgproc PNG::PNG cadinspect_hpdf TBB::tbb nlohmann_json::nlohmann_json)
