#include "io/gltf_loader.hpp"
