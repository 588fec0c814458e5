add_library(mapmaker_plots gnuplot.cpp graticule.cpp healpix_image.cpp map_colours.cpp map_projection.cpp map_raster.cpp)
target_include_directories(mapmaker_plots PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(mapmaker_plots PRIVATE MAPMAKER_GNUPLOT="${GNUPLOT_EXECUTABLE}")
target_link_libraries(mapmaker_plots PRIVATE PkgConfig::HEALPIX mapmaker_warnings)
