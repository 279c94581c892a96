# Pick-and-place (Gopalan et al. 2018; paper §V-C): repeatedly scan the table
# and pick up objects of a kind into the basket.
name: pick
description: Repetitive pick-and-place of cubes (Gopalan et al. 2018)
raw_syntax: prefix
canonical:
  words: {globally: globally}
  bare_root_unary_atom: true
# Other names of a colour the APs say: the red cubes look orange (or pink, peach) on the videos
# people described, so synthesis sometimes says one of these for "red" (synthesis/names.py).
value_names:
  red: [orange, pink, peach]
atomic_propositions:
  - {name: scan, letter: S, phrase: scan, tags: [action],
     descriptions: [scan the table]}
  - {name: any_cubes, letter: A, phrase: any cubes, tags: [object],
     descriptions: [any cubes, all the cubes, every cube, all cubes on the table]}
  - {name: non_red_cubes, letter: R, phrase: any non red cubes, tags: [object],
     descriptions: [any non red cubes, every cube that is not red, all cubes except the red ones,
                    all but the red cubes, any cube that is not red,
                    the cubes that are not red, every cube other than the red ones]}
  - {name: non_blue_cubes, letter: B, phrase: any non blue cubes, tags: [object],
     descriptions: [any non blue cubes, every cube that is not blue, all cubes except the blue ones,
                    all but the blue cubes, any cube that is not blue,
                    the cubes that are not blue, every cube other than the blue ones]}
  - {name: non_yellow_cubes, letter: Y, phrase: any non yellow cubes, tags: [object],
     descriptions: [any non yellow cubes, every cube that is not yellow, all cubes except the yellow ones,
                    all but the yellow cubes, any cube that is not yellow,
                    the cubes that are not yellow, every cube other than the yellow ones]}
  - {name: non_green_cubes, letter: C, phrase: any non green cubes, tags: [object],
     descriptions: [any non green cubes, every cube that is not green, all cubes except the green ones,
                    all but the green cubes, any cube that is not green,
                    the cubes that are not green, every cube other than the green ones]}
structures:
  - name: scan_and_pick
    template: "G((scan U !a) & F a)"
    fill: [{a: object}]
    # human back-translation templates (paper §V-C); slots: nl2ltl_ros/synthesis/realise.py
    english: ["look for and pick up {a} and put them in the crate",
              "scan the table and put {a} into the crate one by one",
              "keep scanning the table , pick up {a} and drop them in the crate"]
