# The fusion benchmark shares the synthetic scenario of the fusion tests (tests/fusion/).
target_include_directories(bench_fusion PRIVATE "${PROJECT_SOURCE_DIR}/tests")
