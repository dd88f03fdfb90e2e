#pragma once
// Moved to the search layer's folder: include "posegeo/search/knn.hpp". This
// forwarding header stays for one release.
#include "posegeo/search/knn.hpp"
