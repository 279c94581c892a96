# Cleanup World (MacGlashan et al. 2015; Gopalan et al. 2018; paper §V-B): a
# robot moves between coloured rooms and pushes a chair.  The dataset does not
# document its letters; X and Z are "the chair brought to the blue/green room"
# (read off the data, as the paper did).
name: cleanup
description: Cleanup World room navigation and object moving (Gopalan et al. 2018)
raw_syntax: prefix
canonical:
  words: {globally: globally}
  # The dataset writes a unary operator on an AP at the top level without
  # brackets: `finally go to the blue room`, but `finally ( … )` everywhere else.
  bare_root_unary_atom: true
atomic_propositions:
  - {name: blue_room, letter: B, phrase: go to the blue room, tags: [room],
     descriptions: [the blue room]}
  - {name: red_room, letter: R, phrase: go to the red room, tags: [room],
     descriptions: [the red room]}
  - {name: yellow_room, letter: Y, phrase: go to the yellow room, tags: [room],
     descriptions: [the yellow room]}
  - {name: green_room, letter: C, phrase: go to the green room, tags: [room],
     descriptions: [the green room]}
  - {name: blue_room_with_chair, letter: X, phrase: go to the blue room with chair, tags: [chair_goal],
     descriptions: [the blue room with the chair]}
  - {name: green_room_with_chair, letter: Z, phrase: go to the green room with chair, tags: [chair_goal],
     descriptions: [the green room with the chair]}
structures:
  - name: visit
    template: "F a"
    fill: [{a: room}]
  - name: sequenced_visit
    template: "F(a & F b)"
    fill:
      - {a: room, b: room}
      # the dataset's only chair tasks start in the red room
      - {a: [red_room], b: chair_goal}
  - name: visit_and_avoid
    template: "F a & G !b"
    fill: [{a: room, b: room}]
  - name: either_then_visit
    template: "F((a | b) & F c)"
    fill: [{a: room, b: room, c: room}]
