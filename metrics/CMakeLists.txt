# metrics: image- and data-level comparison (metrics, registration, maps) and the HTML report.
dvrdiff_module(metrics
  SOURCES image_metrics.cpp data_metrics.cpp colormap.cpp report.cpp report_rays.cpp
  DEPS dvrdiff::specs dvrdiff::render dvrdiff::io TBB::tbb)
