# libzmpctl_view: what `zmpctl view` needs (reading run and compare directories, the page's data,
# the self-contained HTML page). A tool, like core/compare: only the command line and the tests link it.
#
# The page inlines uPlot (npm, pinned by web/package-lock.json, installed by scripts/install-deps.sh
# with `npm ci` in web/) and the project's own web/viewer.js, web/sweep.js (the sweep page),
# web/axes.js (the charts' y axes) and web/viewer.css. All of them are
# embedded into the library at build time (cmake/ZmpctlEmbedFiles.cmake), so the installed zmpctl
# carries them with no share files to find.
set(ZMPCTL_VIEW_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(ZMPCTL_UPLOT_DIST ${ZMPCTL_VIEW_WEB}/node_modules/uplot/dist)
if(NOT EXISTS ${ZMPCTL_UPLOT_DIST}/uPlot.iife.min.js)
  find_program(ZMPCTL_NPM npm)
  if(ZMPCTL_NPM)
    message(STATUS "zmpctl view: uPlot not installed yet; running npm ci in ${ZMPCTL_VIEW_WEB}")
    execute_process(COMMAND ${ZMPCTL_NPM} ci --no-audit --no-fund WORKING_DIRECTORY ${ZMPCTL_VIEW_WEB}
                    RESULT_VARIABLE npm_rc OUTPUT_QUIET)
  endif()
endif()
if(EXISTS ${ZMPCTL_UPLOT_DIST}/uPlot.iife.min.js)
  set(ZMPCTL_VIEW_HAVE_UPLOT 1)
  set(uplot_js ${ZMPCTL_UPLOT_DIST}/uPlot.iife.min.js)
  set(uplot_css ${ZMPCTL_UPLOT_DIST}/uPlot.min.css)
else()
  # The build goes on; `zmpctl view` then says how to fix it (exit 2) instead of writing a page.
  message(WARNING "zmpctl view: uPlot not found in ${ZMPCTL_UPLOT_DIST}; run scripts/install-deps.sh "
                  "(npm ci in core/view/web) and re-run cmake. zmpctl view will refuse to write pages.")
  set(ZMPCTL_VIEW_HAVE_UPLOT 0)
  set(uplot_js ${CMAKE_CURRENT_SOURCE_DIR}/src/empty.txt)
  set(uplot_css ${CMAKE_CURRENT_SOURCE_DIR}/src/empty.txt)
endif()

set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
set(asset_names uplot_js uplot_css viewer_js viewer_css sweep_js axes_js)
set(asset_files ${uplot_js} ${uplot_css} ${ZMPCTL_VIEW_WEB}/viewer.js ${ZMPCTL_VIEW_WEB}/viewer.css
                ${ZMPCTL_VIEW_WEB}/sweep.js ${ZMPCTL_VIEW_WEB}/axes.js)
string(REPLACE ";" "|" asset_names_arg "${asset_names}")  # a ';' would split the command's arguments
string(REPLACE ";" "|" asset_files_arg "${asset_files}")
add_custom_command(OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${assets_cpp} -DNAMES=${asset_names_arg} -DFILES=${asset_files_arg}
          -P ${PROJECT_SOURCE_DIR}/cmake/ZmpctlEmbedFiles.cmake
  DEPENDS ${asset_files} ${PROJECT_SOURCE_DIR}/cmake/ZmpctlEmbedFiles.cmake
  COMMENT "Embedding the viewer's web assets (uPlot, viewer.js, viewer.css, sweep.js, axes.js)" VERBATIM)

file(GLOB ZMPCTL_VIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(zmpctl_view STATIC ${ZMPCTL_VIEW_SOURCES} ${assets_cpp})
target_include_directories(zmpctl_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zmpctl_view PUBLIC zmpctl::core zmpctl_compare)
target_compile_definitions(zmpctl_view PRIVATE ZMPCTL_VIEW_HAVE_UPLOT=${ZMPCTL_VIEW_HAVE_UPLOT})
zmpctl_warnings(zmpctl_view)

# uPlot's licence (MIT) travels with the binary that embeds it.
if(ZMPCTL_VIEW_HAVE_UPLOT)
  install(FILES ${ZMPCTL_UPLOT_DIST}/../LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/zmpctl RENAME uPlot.LICENSE)
endif()
