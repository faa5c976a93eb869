// The precompiled header of every GoogleTest executable (tests/CMakeLists.txt).
#pragma once

// What most tests parse before their first line of their own: GoogleTest, the protocol's
// generated classes (protobuf's headers behind them) and the standard headers they share.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "handd/v1/handd.pb.h"
