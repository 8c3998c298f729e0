// The batch kernel at W = 1 on a CPU without FMA: SLEEF's portable functions (other last bits).
#define SASMC_LANE_W 1
#define SASMC_LANE_FMA 0
#define SASMC_LANE_SUFFIX w1_nofma
#include "lane_entry.hpp"
