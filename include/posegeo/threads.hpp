#pragma once
// Moved to the core layer's folder: include "posegeo/core/threads.hpp". This
// forwarding header stays for one release.
#include "posegeo/core/threads.hpp"
