// The W = 1 kernel with the series recorder, on a CPU with FMA (lane_entry.hpp: its own unit).
#define SASMC_LANE_W 1
#define SASMC_LANE_FMA 1
#define SASMC_LANE_SUFFIX w1
#define SASMC_LANE_RECORDED 1
#include "lane_entry.hpp"
