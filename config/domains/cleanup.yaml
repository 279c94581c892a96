# Cleanup World (MacGlashan et al. 2015; Gopalan et al. 2018; paper §V-B): a
# robot moves between coloured rooms and pushes a chair.  The dataset does not
# document its letters; X and Z are "the chair brought to the blue/green room"
# (read off the data, as the paper did).  An AP's `actions` are the ways of achieving it,
# including the two-step "get the chair and push it into …" people use for one goal.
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
     descriptions: [the blue room, the blue area, the room painted blue]}
  - {name: red_room, letter: R, phrase: go to the red room, tags: [room],
     descriptions: [the red room, the red area, the room painted red]}
  - {name: yellow_room, letter: Y, phrase: go to the yellow room, tags: [room],
     descriptions: [the yellow room, the yellow area, the room painted yellow]}
  - {name: green_room, letter: C, phrase: go to the green room, tags: [room],
     descriptions: [the green room, the green area, the room painted green]}
  - {name: blue_room_with_chair, letter: X, phrase: go to the blue room with chair, tags: [chair_goal],
     descriptions: [the blue room with the chair],
     actions: [push the chair into the blue room, bring the chair to the blue room,
               move the chair into the blue room, take the chair to the blue room,
               move the chair to the blue room, get the chair and push it into the blue room,
               grab the chair and bring it to the blue room, find the chair and take it to the blue room]}
  - {name: green_room_with_chair, letter: Z, phrase: go to the green room with chair, tags: [chair_goal],
     descriptions: [the green room with the chair],
     actions: [push the chair into the green room, bring the chair to the green room,
               move the chair into the green room, take the chair to the green room,
               move the chair to the green room, get the chair and push it into the green room,
               grab the chair and bring it to the green room, find the chair and take it to the green room]}
# `english:` holds the human back-translation templates, one structure each (the
# paper's ten annotations: one per structure plus the AP descriptions above);
# slots are documented in nl2ltl_ros/synthesis/realise.py.
structures:
  - name: visit
    template: "F a"
    fill: [{a: room}]
    english: ["{go:a}"]
  - name: sequenced_visit
    template: "F(a & F b)"
    fill:
      - {a: room, b: room}
      # the dataset's only chair tasks start in the red room
      - {a: [red_room], b: chair_goal}
    english: ["{go:a} first , and then {go:b}"]
  - name: visit_and_avoid
    template: "F a & G !b"
    fill: [{a: room, b: room}]
    english: ["{go:a} , and do not ever go to {b}"]
  - name: either_then_visit
    template: "F((a | b) & F c)"
    fill: [{a: room, b: room, c: room}]
    english: ["{go:a} or {go:b} to finally {go:c}"]
