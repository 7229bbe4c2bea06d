# The ground-truth graph (tools/graph) and `situated map graph`.
situated_add_test(graph_test SOURCES graph_test.cpp LIBS situated_graph situated_workspace nlohmann_json::nlohmann_json)
add_dependencies(graph_test situated)
