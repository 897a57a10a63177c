// A deformer that reads a file: the layer check must reject this include (test
// kernel_layers_check_rejects_an_upward_include).
#include <ccm/io/mesh_io.hpp>
