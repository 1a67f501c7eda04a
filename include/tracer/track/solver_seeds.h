// Seeds for the curves of a pair at one time from the subdivision solver (trace/
// intersection_seeds.h: every component's boundary and seam crossings and the critical points
// of A's parameters along it), for where OCCT's GeomInt_IntSS fails (it raises on some rational
// faces, as the spherical corner of a filleted box, whose B-spline has a pole on its boundary).
// Costlier than IntSS (tens of milliseconds), so only its backup.
#pragma once

#include <vector>

#include "tracer/track/intersection_pair.h"

namespace tracer {

// Refined samples on the intersection at time t, inside both faces' domains (copies of one
// point not merged). The surfaces at t are the snapshots (exact for static and translated
// faces, fitted within `tolerance` otherwise). Throws what the solver throws.
std::vector<Sample> solverSeeds(const IntersectionPair& pair, double t, double tolerance);

}  // namespace tracer
