# scanmend_web_assets: the page of `scanmend serve` (web/index.html, web/app.js, web/js/*.js,
# web/style.css) and the three.js files it imports (from web/node_modules, installed by
# scripts/install-deps with `npm ci`), embedded as byte arrays in a source generated at build
# time by cmake/web_assets_embed.cmake, so the binary serves the page offline. Implements
# include/scanmend/serve/web_assets.h.
#
# Without web/node_modules the build still succeeds: a warning at configure time, and the
# embedded index.html is a one-line page saying the libraries are missing. Running
# scripts/install-deps later re-runs the configure step by itself (the glob below watches for
# three's package.json).
include_guard(GLOBAL)

set(SCANMEND_WEB_DIR ${PROJECT_SOURCE_DIR}/web)
set(_web_three ${SCANMEND_WEB_DIR}/node_modules/three)

# The page's own files, at their path under web/.
file(GLOB _web_page_files CONFIGURE_DEPENDS RELATIVE ${SCANMEND_WEB_DIR}
     ${SCANMEND_WEB_DIR}/index.html ${SCANMEND_WEB_DIR}/app.js ${SCANMEND_WEB_DIR}/style.css
     ${SCANMEND_WEB_DIR}/js/*.js)
# Re-configure when three.js appears or changes version.
file(GLOB _web_three_present CONFIGURE_DEPENDS ${_web_three}/package.json)

set(_web_assets "")
set(_web_asset_files "")
# For tests/e2e: whether the real page is embedded, and the list of what is (cache variables, so
# they reach the tests folder from wherever this file is included).
set(SCANMEND_WEB_THREE_PRESENT 0 CACHE INTERNAL "three.js found in web/node_modules")
if(_web_three_present)
  set(SCANMEND_WEB_THREE_PRESENT 1 CACHE INTERNAL "three.js found in web/node_modules")
  foreach(rel IN LISTS _web_page_files)
    list(APPEND _web_assets "/${rel}|${SCANMEND_WEB_DIR}/${rel}")
    list(APPEND _web_asset_files ${SCANMEND_WEB_DIR}/${rel})
  endforeach()
  # Only the three.js files the page imports (through the import map in index.html), and the
  # licence that must travel with them.
  foreach(pair IN ITEMS
          "/three/three.module.js|build/three.module.js"
          "/three/three.core.js|build/three.core.js"
          "/three/addons/controls/OrbitControls.js|examples/jsm/controls/OrbitControls.js"
          "/three/addons/controls/TransformControls.js|examples/jsm/controls/TransformControls.js"
          "/three/LICENSE|LICENSE")
    string(REPLACE "|" ";" parts "${pair}")
    list(GET parts 0 url)
    list(GET parts 1 rel)
    list(APPEND _web_assets "${url}|${_web_three}/${rel}")
    list(APPEND _web_asset_files ${_web_three}/${rel})
  endforeach()
else()
  message(WARNING "scanmend: web/node_modules is missing, so `scanmend serve` will show only a "
                  "message instead of its page. Run scripts/install-deps to install three.js.")
  set(_web_fallback ${CMAKE_CURRENT_BINARY_DIR}/web_assets/index.html)
  file(CONFIGURE OUTPUT ${_web_fallback} @ONLY CONTENT
       "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>scanmend serve</title></head><body><p id=\"missing-libraries\">The page's libraries (three.js) were not installed when scanmend was built: run scripts/install-deps, then rebuild.</p></body></html>\n")
  list(APPEND _web_assets "/index.html|${_web_fallback}")
  list(APPEND _web_asset_files ${_web_fallback})
endif()

# The list of assets goes to the generator through a manifest (one "url|file" a line), rewritten
# only when it changes, so the embedding re-runs when a file is added or removed.
set(_web_manifest ${CMAKE_CURRENT_BINARY_DIR}/web_assets/manifest.txt)
set(SCANMEND_WEB_ASSETS_MANIFEST ${_web_manifest} CACHE INTERNAL "list of the embedded assets")
list(JOIN _web_assets "\n" _web_manifest_text)
file(CONFIGURE OUTPUT ${_web_manifest} CONTENT "${_web_manifest_text}\n" @ONLY)

set(_web_generated ${CMAKE_CURRENT_BINARY_DIR}/web_assets/web_assets_data.cpp)
add_custom_command(
  OUTPUT ${_web_generated}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_web_generated} -DMANIFEST=${_web_manifest}
          -P ${PROJECT_SOURCE_DIR}/cmake/web_assets_embed.cmake
  DEPENDS ${_web_manifest} ${_web_asset_files} ${PROJECT_SOURCE_DIR}/cmake/web_assets_embed.cmake
  COMMENT "Embedding the page of scanmend serve"
  VERBATIM)

add_library(scanmend_web_assets STATIC ${PROJECT_SOURCE_DIR}/src/web_assets/web_assets.cpp
                                       ${_web_generated})
add_library(scanmend::web_assets ALIAS scanmend_web_assets)
target_include_directories(scanmend_web_assets
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src/web_assets)
target_compile_features(scanmend_web_assets PUBLIC cxx_std_20)
target_compile_options(scanmend_web_assets PRIVATE -Wall -Wextra -Wpedantic)
# Each asset is one long string literal, longer than the 65,536 characters ISO C++ promises;
# GCC and Clang take any length.
set_source_files_properties(${_web_generated} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
