#pragma once
// The page `situated view` serves at / (tools/view/web/index.html, built in).
#include <string_view>

namespace situated::view {
std::string_view page_html();
}  // namespace situated::view
