// Core data that includes Assimp: the layer check must reject this too.
#include <assimp/scene.h>
