# Acceptance measurements (a plain program, run by hand) and the Google Benchmark of detection.
scanmend_add_benchmark(detect_eval SOURCES detect/detect_eval.cpp
  DEPENDS scanmend_detect scanmend_io scanmend_geometry)
