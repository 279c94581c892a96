# The drone domain's world: a three-floor building, in metres.
#
# No public map of the original dataset exists (its source grid world had three
# floors of 2x2 rooms and no landmarks), so this is our own design:
#   footprint 12 m (x) x 8 m (y), three 3 m storeys (z 0-3, 3-6, 6-9) with open
#   stairwells, i.e. the drone may fly between floors anywhere (no slabs modelled
#   as obstacles). Each floor has two 4 m x 4 m coloured rooms in opposite
#   corners and a central hall (x 4-8); rooms span their floor's full height,
#   so every room lies inside exactly one floor. Landmarks are 1 m cubes:
#   landmark_1 in the first-floor hall, landmark_2 inside the green room
#   (second floor), landmark_3 in the third-floor hall.
#   So F(landmark_2 & !green_room) or F(blue_room & !first_floor) are
#   unsatisfiable by geometry, and the planner says so.
# Regions are H-polytopes; `box:` is shorthand. `color` is RGB for viewers.
name: drone
description: three-floor building, 6 coloured rooms, 3 landmarks, floors as slabs
bounds: {min: [0.0, 0.0, 0.0], max: [12.0, 8.0, 9.0]}
start: [6.0, 4.0, 1.0]        # first-floor hall, in no room
regions:
  first_floor:  {box: {min: [0.0, 0.0, 0.0], max: [12.0, 8.0, 3.0]}, color: [200, 200, 200]}
  second_floor: {box: {min: [0.0, 0.0, 3.0], max: [12.0, 8.0, 6.0]}, color: [170, 170, 170]}
  third_floor:  {box: {min: [0.0, 0.0, 6.0], max: [12.0, 8.0, 9.0]}, color: [140, 140, 140]}
  blue_room:    {box: {min: [0.0, 0.0, 0.0], max: [4.0, 4.0, 3.0]}, color: [40, 90, 230]}
  red_room:     {box: {min: [8.0, 4.0, 0.0], max: [12.0, 8.0, 3.0]}, color: [220, 40, 40]}
  green_room:   {box: {min: [0.0, 4.0, 3.0], max: [4.0, 8.0, 6.0]}, color: [40, 180, 60]}
  yellow_room:  {box: {min: [8.0, 0.0, 3.0], max: [12.0, 4.0, 6.0]}, color: [235, 210, 40]}
  purple_room:  {box: {min: [0.0, 0.0, 6.0], max: [4.0, 4.0, 9.0]}, color: [140, 60, 190]}
  orange_room:  {box: {min: [8.0, 4.0, 6.0], max: [12.0, 8.0, 9.0]}, color: [245, 140, 30]}
  landmark_1:   {box: {min: [5.5, 1.0, 0.5], max: [6.5, 2.0, 1.5]}, color: [255, 255, 255]}
  landmark_2:   {box: {min: [1.0, 6.0, 3.5], max: [2.0, 7.0, 4.5]}, color: [255, 255, 255]}
  landmark_3:   {box: {min: [5.5, 6.0, 7.0], max: [6.5, 7.0, 8.0]}, color: [255, 255, 255]}
# Optional obstacles (always avoided, continuous trajectory included), e.g.
#   - {name: pillar, box: {min: [5.8, 3.8, 0.0], max: [6.2, 4.2, 9.0]}}
obstacles: []
