#include "io/scene_file.hpp"
