#include "io/image_io.hpp"
