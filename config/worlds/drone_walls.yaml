# The drone world with walls: same building, same APs (regions), plus obstacles.
#
# Footprint 12 m (x) x 8 m (y), three 3 m storeys; rooms in the corners (x 0-4 or 8-12),
# a hall in the middle (x 4-8).  Obstacles (always avoided by the whole continuous path):
#   * floor slabs at z = 3 and z = 6 (0.2 m thick) over the whole footprint except a
#     stair opening in the hall: x 4.1-7.9, y 6-8 at z = 3 (north end), y 0-2 at z = 6
#     (south end), so going up two floors crosses the hall;
#   * hall walls at x = 4 and x = 8 (0.2 m thick, full height) with doorway slots
#     (1 m wide): at y 1.5-2.5 and 5.5-6.5 on x = 4 (blue, purple / green rooms), at
#     y 1.5-2.5 and 5.5-6.5 on x = 8 (yellow / red, orange rooms);
#   * side walls at y = 4 in both wings (x 0-4 and 8-12, full height, no door), so a room is
#     entered only through its doorway from the hall.
# So "go to the green room" from the first-floor hall means: up through the opening at the
# north end, then through the door at y 5.5-6.5.  Regions share faces with obstacles; a
# region's inside may be partly wall (the wall belongs to the room, the path avoids it).
name: drone_walls
description: the drone building with floor slabs (stair openings) and room walls (doorways)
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
obstacles:
  # slab at z = 3, opening x 4.1-7.9, y 6-8
  - {name: slab_1_west,  box: {min: [0.0, 0.0, 2.9], max: [4.1, 8.0, 3.1]}}
  - {name: slab_1_east,  box: {min: [7.9, 0.0, 2.9], max: [12.0, 8.0, 3.1]}}
  - {name: slab_1_hall,  box: {min: [4.1, 0.0, 2.9], max: [7.9, 6.0, 3.1]}}
  # slab at z = 6, opening x 4.1-7.9, y 0-2
  - {name: slab_2_west,  box: {min: [0.0, 0.0, 5.9], max: [4.1, 8.0, 6.1]}}
  - {name: slab_2_east,  box: {min: [7.9, 0.0, 5.9], max: [12.0, 8.0, 6.1]}}
  - {name: slab_2_hall,  box: {min: [4.1, 2.0, 5.9], max: [7.9, 8.0, 6.1]}}
  # hall wall x = 4, doorways y 1.5-2.5 and 5.5-6.5
  - {name: wall_w_south, box: {min: [3.9, 0.0, 0.0], max: [4.1, 1.5, 9.0]}}
  - {name: wall_w_mid,   box: {min: [3.9, 2.5, 0.0], max: [4.1, 5.5, 9.0]}}
  - {name: wall_w_north, box: {min: [3.9, 6.5, 0.0], max: [4.1, 8.0, 9.0]}}
  # hall wall x = 8, doorways y 1.5-2.5 and 5.5-6.5
  - {name: wall_e_south, box: {min: [7.9, 0.0, 0.0], max: [8.1, 1.5, 9.0]}}
  - {name: wall_e_mid,   box: {min: [7.9, 2.5, 0.0], max: [8.1, 5.5, 9.0]}}
  - {name: wall_e_north, box: {min: [7.9, 6.5, 0.0], max: [8.1, 8.0, 9.0]}}
  # side walls y = 4 in both wings
  - {name: side_west,    box: {min: [0.0, 3.9, 0.0], max: [3.9, 4.1, 9.0]}}
  - {name: side_east,    box: {min: [8.1, 3.9, 0.0], max: [12.0, 4.1, 9.0]}}
