# The daemon's web page: a LiveSink that serves a live 3D view over HTTP (cpp-httplib), with the
# page's files (page/, installed to share/imutrack/web) and Debian's three.js.
pkg_check_modules(cpp_httplib REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib>=0.11)
imutrack_library(web
  src/live_view.cpp)
target_link_libraries(imutrack_web PUBLIC imutrack::daemon PRIVATE imutrack::logs PkgConfig::cpp_httplib)

# three.js as Debian's libjs-three installs it; the page loads it from the daemon.
set(IMUTRACK_THREE_JS /usr/share/javascript/three/three.min.js CACHE FILEPATH
    "three.js, served to the web view")
set(IMUTRACK_THREE_JS ${IMUTRACK_THREE_JS} PARENT_SCOPE)
