# The office domain's world (config/domains/office.yaml): one storey, 20 m x 10 m x 3 m,
# a corridor along the middle (y 4-6) with rooms on both sides, all 3 m high.
#   south (y 0-4): reception, kitchen, meeting room 1, meeting room 2, restroom
#   north (y 6-10): server room, printer room, mail room, manager's office, elevator
# Our own layout, for the "use your own building" walkthrough in README.md.
name: office
description: one office storey, ten rooms off a central corridor
bounds: {min: [0.0, 0.0, 0.0], max: [20.0, 10.0, 3.0]}
start: [10.0, 5.0, 1.0]       # in the corridor, in no room
regions:
  reception:      {box: {min: [0.0, 0.0, 0.0], max: [4.0, 4.0, 3.0]}, color: [230, 200, 120]}
  kitchen:        {box: {min: [4.0, 0.0, 0.0], max: [8.0, 4.0, 3.0]}, color: [240, 150, 60]}
  meeting_room_1: {box: {min: [8.0, 0.0, 0.0], max: [12.0, 4.0, 3.0]}, color: [80, 160, 230]}
  meeting_room_2: {box: {min: [12.0, 0.0, 0.0], max: [16.0, 4.0, 3.0]}, color: [60, 110, 200]}
  restroom:       {box: {min: [16.0, 0.0, 0.0], max: [20.0, 4.0, 3.0]}, color: [200, 200, 200]}
  server_room:    {box: {min: [0.0, 6.0, 0.0], max: [4.0, 10.0, 3.0]}, color: [120, 120, 140]}
  printer_room:   {box: {min: [4.0, 6.0, 0.0], max: [8.0, 10.0, 3.0]}, color: [170, 120, 200]}
  mail_room:      {box: {min: [8.0, 6.0, 0.0], max: [12.0, 10.0, 3.0]}, color: [120, 200, 120]}
  manager_office: {box: {min: [12.0, 6.0, 0.0], max: [17.0, 10.0, 3.0]}, color: [200, 80, 80]}
  elevator:       {box: {min: [17.0, 6.0, 0.0], max: [20.0, 10.0, 3.0]}, color: [90, 90, 90]}
obstacles: []
