// A true graph's JSON (situated map graph --out): parse, then what goal and view do with it.
#include <nlohmann/json.hpp>

#include "situated/graph/graph.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace situated;
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  graph::Graph g;
  try {
    g = graph::graph_from_json(j);
  } catch (const std::runtime_error&) {
    return 0;
  }
  graph::to_json(g);
  if (g.size() <= 64) graph::routes_json(g, 4);
  return 0;
}
