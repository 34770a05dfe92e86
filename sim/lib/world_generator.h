#pragma once
// A family of office worlds from a seed, for measuring the landmark extractor in buildings it
// has never seen. Each world is a rectangular floor (12-30 m by 10-20 m, storey 2.5-3.2 m)
// in one of three layouts:
//   corridor: a corridor (1.6-2.6 m wide) along the long side, rooms off both sides;
//   rooms:    a grid of 2x2 or 3x2 rooms, doors in the partitions between them;
//   open:     an open space with one or two enclosed rooms along its walls.
// Doors follow building norms: 0.75-1.25 m wide (single leaves up to 1.05 m, double leaves
// from 1.1 m) by 1.95-2.25 m, framed or not, some glazed, painted from a broad palette (wood
// tones, whites and greys, colours), with lever, knob or bar handles at 0.9-1.1 m; exit doors
// in the outer walls. Fire extinguishers (radius 6-10 cm, 0.35-0.7 m tall, reds) stand on
// the floor or hang on walls with their bottom at 0.6-1.2 m. Distractors: cabinets and lockers
// against walls (some door-sized and in door paints), desks, bins (some red), posters and
// signs in door and extinguisher colours, windows in the outer walls. Walls, floors and
// ceilings vary in colour. Lighting (day, night) is the renderer's, not the world's.
//
// Everything is placed so that the strict world reader accepts the world: decals lie flat on
// a free stretch of a wall face, nothing overlaps a door or another item on the same face.
#include <cstdint>
#include <string>

#include "world.h"

namespace comap::sim {

enum class WorldLayout : std::uint8_t { corridor, rooms, open };
const char* to_string(WorldLayout layout);

// The world of `seed` (deterministic); its name is "generated-<seed>-<layout>".
WorldSpec generate_world(std::uint64_t seed);
// The layout generate_world(seed) uses (for grouping results by family).
WorldLayout generated_layout(std::uint64_t seed);

}  // namespace comap::sim
