# An office floor (our own domain, for the lifted translator's held-out test):
# a mobile robot delivering things between the rooms of one storey.  No model is
# trained on it; `translate --model LIFTED --domain office` grounds commands in
# the names and descriptions below.  The matching world is config/worlds/office.yaml.
name: office
description: Office floor for delivery robots (nl2ltl_ros's own held-out domain)
raw_syntax: infix
canonical:
  words: {globally: always}
atomic_propositions:
  - {name: reception, phrase: the reception, tags: [room],
     descriptions: [the reception, the front desk, the lobby, the entrance]}
  - {name: kitchen, phrase: the kitchen, tags: [room],
     descriptions: [the kitchen, the break room, the coffee corner, the pantry]}
  - {name: meeting_room_1, phrase: meeting room 1, tags: [room],
     descriptions: [meeting room 1, meeting room one, the first meeting room]}
  - {name: meeting_room_2, phrase: meeting room 2, tags: [room],
     descriptions: [meeting room 2, meeting room two, the second meeting room]}
  - {name: server_room, phrase: the server room, tags: [room],
     descriptions: [the server room, the data closet, the machine room]}
  - {name: printer_room, phrase: the printer room, tags: [room],
     descriptions: [the printer room, the copy room, the printers]}
  - {name: mail_room, phrase: the mail room, tags: [room],
     descriptions: [the mail room, the post room, the mailboxes]}
  - {name: manager_office, phrase: the manager's office, tags: [room],
     descriptions: [the manager's office, the boss's office, the corner office]}
  - {name: restroom, phrase: the restroom, tags: [room],
     descriptions: [the restroom, the toilets, the bathroom]}
  - {name: elevator, phrase: the elevator, tags: [room],
     descriptions: [the elevator, the lift]}
# The task shapes this building supports (names as in the lifted pattern library,
# nl2ltl_ros/lifted/patterns.py); the lifted translator answers only with these.
structures:
  - {name: visit, template: "F a"}
  - {name: sequenced_visit, template: "F(a & F b)"}
  - {name: sequenced_visit_3, template: "F(a & F(b & F c))"}
  - {name: unordered_visits, template: "F a & F b"}
  - {name: unordered_visits_3, template: "F a & F b & F c"}
  - {name: visit_either, template: "F(a | b)"}
  - {name: either_then_visit, template: "F((a | b) & F c)"}
  - {name: visit_and_avoid, template: "F a & G !b"}
  - {name: avoid_until, template: "!a U b"}
  - {name: until, template: "a U b"}
  - {name: patrol, template: "G F a & G F b"}
  - {name: response, template: "G(a -> F b)"}
  - {name: avoid, template: "G !a"}
  - {name: stay, template: "F G a"}
