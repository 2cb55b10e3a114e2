# The daemon's web page: a LiveSink that serves a live 3D view over HTTP from one poll() loop of
# its own, with the page's files (page/, installed to share/imutrack/web) and Debian's three.js.
# (cpp-httplib, a thread per connection, is the tests' HTTP client.)
pkg_check_modules(cpp_httplib REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib>=0.11)
imutrack_library(web
  src/http_request.cpp
  src/http_connection.cpp
  src/page_files.cpp
  src/live_view.cpp)
target_link_libraries(imutrack_web PUBLIC imutrack::daemon PRIVATE imutrack::logs)

# three.js as Debian's libjs-three installs it; the page loads it from the daemon.
set(IMUTRACK_THREE_JS /usr/share/javascript/three/three.min.js CACHE FILEPATH
    "three.js, served to the web view")
set(IMUTRACK_THREE_JS ${IMUTRACK_THREE_JS} PARENT_SCOPE)
