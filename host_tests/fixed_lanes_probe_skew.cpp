// fixed_lanes_probe_skew.cpp - fixed_lanes_probe.cpp compiled with the lanes' division and
// square-root estimates deliberately wrong (DEM_FX8_SKEW, kernel/fixed_lanes.h), for the
// test that their integer certificates alone decide every result.
#define DEM_FX8_SKEW 1
#define FIXED_LANES_PROBE_NS fixed_lanes_probe_skew
#include "fixed_lanes_probe.cpp"
