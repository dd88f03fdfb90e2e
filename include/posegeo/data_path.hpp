#pragma once
// Moved to the data-set layer: include "posegeo/dataset/data_path.hpp". This
// forwarding header stays for one release.
#include "posegeo/dataset/data_path.hpp"
