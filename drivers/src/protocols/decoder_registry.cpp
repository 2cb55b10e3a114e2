#include <memory>

#include "imutrack/drivers/protocols/ascii_lines.hpp"
#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/mip.hpp"
#include "imutrack/drivers/protocols/vectornav.hpp"
#include "imutrack/drivers/protocols/witmotion.hpp"
#include "imutrack/drivers/protocols/xsens_mtdata2.hpp"

namespace imutrack {

const std::vector<std::string>& decoder_protocols() {
  static const std::vector<std::string> names{
      std::string(xsens::Protocol::kName), std::string(mip::Protocol::kName),
      std::string(vectornav::Protocol::kName), std::string(witmotion::Protocol::kName),
      std::string(ascii::Protocol::kName)};
  return names;
}

std::unique_ptr<Decoder> make_decoder(std::string_view protocol, const DecoderOptions& options) {
  if (protocol == xsens::Protocol::kName) return std::make_unique<xsens::Decoder>();
  if (protocol == mip::Protocol::kName) return std::make_unique<mip::Decoder>();
  if (protocol == vectornav::Protocol::kName) return std::make_unique<vectornav::Decoder>();
  if (protocol == witmotion::Protocol::kName) return std::make_unique<witmotion::Decoder>();
  if (protocol == ascii::Protocol::kName) {
    return std::make_unique<ascii::Decoder>(options.ascii_columns);
  }
  return nullptr;
}

}  // namespace imutrack
