# Drone planning (Oh et al. 2019; paper §V-A): a quadrotor in a three-floor
# building with six coloured rooms and three landmarks.
name: drone
description: Drone navigation in a three-floor building (Oh et al. 2019)
raw_syntax: infix
# The dataset's infix conventions: `F ( a )`, `~ ( a ) U ( b )`, but `F ( a & ~ b )`.
infix_style:
  symbols: {not: "~"}
  bracket_unary_operand: true
  bare_negated_atom_under: [and]
  bracket_atom_operands_of: [until]
canonical:
  words: {globally: always}
  bare_root_unary_atom: false
atomic_propositions:
  - {name: blue_room, phrase: the blue room, tags: [room],
     descriptions: [the blue room, the blue area, the room painted blue]}
  - {name: green_room, phrase: the green room, tags: [room],
     descriptions: [the green room, the green area, the room painted green]}
  - {name: red_room, phrase: the red room, tags: [room],
     descriptions: [the red room, the red area, the room painted red]}
  - {name: yellow_room, phrase: the yellow room, tags: [room],
     descriptions: [the yellow room, the yellow area, the room painted yellow]}
  - {name: purple_room, phrase: the purple room, tags: [room],
     descriptions: [the purple room, the purple area, the room painted purple]}
  - {name: orange_room, phrase: the orange room, tags: [room],
     descriptions: [the orange room, the orange area, the room painted orange]}
  - {name: landmark_1, phrase: landmark 1, tags: [landmark],
     descriptions: [landmark 1, landmark one, the first landmark]}
  - {name: landmark_2, phrase: landmark 2, tags: [landmark],
     descriptions: [landmark 2, landmark two, the second landmark]}
  - {name: landmark_3, phrase: landmark 3, tags: [landmark],
     descriptions: [landmark 3, landmark three, the third landmark]}
  - {name: first_floor, phrase: the first floor, tags: [floor],
     descriptions: [the first floor, the ground floor, floor one]}
  - {name: second_floor, phrase: the second floor, tags: [floor],
     descriptions: [the second floor, the middle floor, floor two]}
  - {name: third_floor, phrase: the third floor, tags: [floor],
     descriptions: [the third floor, the top floor, floor three]}
structures:
  - {name: visit, template: "F a"}
  - {name: sequenced_visit, template: "F(a & F b)"}
  - {name: visit_and_always, template: "F a & G b"}
  - {name: visit_while_avoiding, template: "F(a & !b)"}
  - {name: avoid_until, template: "!a U b"}
