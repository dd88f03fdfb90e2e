#pragma once
// Moved to the data-set layer: include "posegeo/dataset/motion_loader.hpp". This
// forwarding header stays for one release.
#include "posegeo/dataset/motion_loader.hpp"
