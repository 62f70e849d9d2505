# io — the edges: the car file, tracks, materials and spectra in; results.json,
# report.md, plots and shop files out; the JSON entry points of the bindings
include(GNUInstallDirs)
add_library(io OBJECT car.c yaml_tree.c text.c data.c track.c material.c outdir.c plot.c plots.c json.c
            sheet.c rings.c report.c write.c api.c telemetry.c summary.c report_html.c report_pdf.c plot_title.c
            engagement.c)
target_include_directories(io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
file(RELATIVE_PATH DOGBOX_DATA_FROM_LIB "${CMAKE_INSTALL_FULL_LIBDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/dogbox")
target_compile_definitions(io PRIVATE DOGBOX_VERSION="${PROJECT_VERSION}"
                           DOGBOX_SOURCE_DATA_DIR="${DOGBOX_DATA_DIR}"
                           DOGBOX_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/dogbox"
                           DOGBOX_DATA_FROM_LIB="${DOGBOX_DATA_FROM_LIB}")
target_link_libraries(io PUBLIC design cad_out PkgConfig::YAML PkgConfig::JANSSON PkgConfig::PLPLOT
                      PkgConfig::CMARK ${CMARK_EXTENSIONS_LIB} ${CMAKE_DL_LIBS}
                      PRIVATE parallel) # the gear solids side by side (write.c)
