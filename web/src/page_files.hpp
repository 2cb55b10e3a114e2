// The files the web view serves, read into memory once at start: the page's own (index.html,
// view.js, style.css), three.js, and the status flags in words. Nothing else is served, and
// nothing is looked up on disk per request, so no request can reach another file: not by a
// symbolic link in the page folder (refused at start when it leads out of it), not by "..", an
// encoded separator or a NUL.
#pragma once

#include <map>
#include <string>
#include <string_view>

namespace imutrack::web {

struct PageFile {
  std::string content_type;
  std::string body;
};

class PageFiles {
 public:
  /// Throws IoError naming the file that is missing, unreadable or outside page_dir.
  PageFiles(const std::string& page_dir, const std::string& three_js_path);
  /// The file served at `path` ("/", "/view.js", "/three.js", "/flags.json"); nullptr if none.
  const PageFile* find(std::string_view path) const;

 private:
  std::map<std::string, PageFile, std::less<>> files_;
};

}  // namespace imutrack::web
