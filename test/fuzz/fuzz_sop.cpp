// libFuzzer target: the SOP reader must throw InputError or succeed, never crash.
#include <cstdint>
#include <string>

#include "object_search_planner/core/errors.h"
#include "object_search_planner/io/sop_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    osp::parseSop(std::string(reinterpret_cast<const char*>(data), size), "fuzz.sop");
  } catch (const osp::InputError&) {}
  return 0;
}
