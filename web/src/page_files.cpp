#include "page_files.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/tracker/status_names.hpp"

namespace imutrack::web {

namespace {

namespace fs = std::filesystem;

constexpr const char* kOrbitControlsPath = "examples/js/controls/OrbitControls.js";

std::string contents_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw IoError("the web view: cannot read " + file.string());
  return text.str();
}

// A file of the page folder, which must be a regular file there: a symbolic link that leads out
// of the folder would serve whatever it names.
std::string page_file(const fs::path& folder, const char* name) {
  const fs::path file = folder / name;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw IoError("the web view's page files are missing: no " + file.string());
  }
  const fs::path real = fs::canonical(file, ec);
  const fs::path real_folder = fs::canonical(folder, ec);
  if (ec || real.parent_path() != real_folder) {
    throw IoError("the web view: " + file.string() + " leads out of the page's folder (a link to " +
                  real.string() + "): not served");
  }
  return contents_of(file);
}

// {"256":"at_rest",...}: the page names the status bits with the tracker's own words.
std::string status_flags_json() {
  std::string json = "{";
  for (int bit = 0; bit < 32; ++bit) {
    const std::uint32_t flag = 1u << bit;
    const std::string name = status_names(flag);
    if (name == "unknown bits") continue;
    if (json.size() > 1) json += ",";
    json += "\"" + std::to_string(flag) + "\":\"" + name + "\"";
  }
  return json + "}";
}

}  // namespace

PageFiles::PageFiles(const std::string& page_dir, const std::string& three_js_path) {
  const fs::path folder(page_dir);
  const std::string index = page_file(folder, "index.html");
  std::error_code ec;
  if (!fs::is_regular_file(three_js_path, ec)) {
    throw IoError("the web view's three.js is missing: no " + three_js_path +
                  " (Debian's package libjs-three has it)");
  }
  files_["/"] = {"text/html; charset=utf-8", index};
  files_["/index.html"] = {"text/html; charset=utf-8", index};
  files_["/view.js"] = {"text/javascript; charset=utf-8", page_file(folder, "view.js")};
  files_["/style.css"] = {"text/css; charset=utf-8", page_file(folder, "style.css")};
  files_["/three.js"] = {"text/javascript; charset=utf-8", contents_of(three_js_path)};
  files_["/flags.json"] = {"application/json", status_flags_json()};
  // three.js's orbit controls (mouse or touch turns the camera), where Debian's libjs-three has
  // them beside three.min.js; without them the camera stays where it is.
  const fs::path orbit = fs::path(three_js_path).parent_path() / kOrbitControlsPath;
  if (fs::is_regular_file(orbit, ec)) {
    files_["/orbit-controls.js"] = {"text/javascript; charset=utf-8", contents_of(orbit)};
  }
}

const PageFile* PageFiles::find(std::string_view path) const {
  const auto it = files_.find(path);
  return it == files_.end() ? nullptr : &it->second;
}

}  // namespace imutrack::web
