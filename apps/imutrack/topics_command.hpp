// `imutrack topics LOG`: what a ROS 1 bag or MCAP file holds, topic by topic.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_topics_command(CLI::App& app);

}  // namespace imutrack
