# tests/metrics: image and data metrics against hand-computed values, colormaps and maps,
# the report, and the metrics on real renders of both engines.
dvrdiff_test(metrics
  SOURCES image_metrics_test.cpp data_metrics_test.cpp colormap_test.cpp report_test.cpp report_rays_test.cpp
    render_metrics_test.cpp
  DEPS dvrdiff::metrics)
