#include <memory>

#include "imutrack/drivers/decoder.hpp"
#include "imutrack/drivers/mip.hpp"
#include "imutrack/drivers/xsens_mtdata2.hpp"

namespace imutrack {

const std::vector<std::string>& decoder_protocols() {
  static const std::vector<std::string> names{std::string(xsens::Protocol::kName),
                                              std::string(mip::Protocol::kName)};
  return names;
}

std::unique_ptr<Decoder> make_decoder(std::string_view protocol) {
  if (protocol == xsens::Protocol::kName) return std::make_unique<xsens::Decoder>();
  if (protocol == mip::Protocol::kName) return std::make_unique<mip::Decoder>();
  return nullptr;
}

}  // namespace imutrack
