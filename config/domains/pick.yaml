# Pick-and-place (Gopalan et al. 2018; paper §V-C): repeatedly scan the table
# and pick up objects of a kind into the basket.
name: pick
description: Repetitive pick-and-place of cubes (Gopalan et al. 2018)
raw_syntax: prefix
canonical:
  words: {globally: globally}
  bare_root_unary_atom: true
atomic_propositions:
  - {name: scan, letter: S, phrase: scan, tags: [action],
     descriptions: [scan the table]}
  - {name: any_cubes, letter: A, phrase: any cubes, tags: [object],
     descriptions: [any cubes, all the cubes]}
  - {name: non_red_cubes, letter: R, phrase: any non red cubes, tags: [object],
     descriptions: [any non red cubes, every cube that is not red]}
  - {name: non_blue_cubes, letter: B, phrase: any non blue cubes, tags: [object],
     descriptions: [any non blue cubes, every cube that is not blue]}
  - {name: non_yellow_cubes, letter: Y, phrase: any non yellow cubes, tags: [object],
     descriptions: [any non yellow cubes, every cube that is not yellow]}
  - {name: non_green_cubes, letter: C, phrase: any non green cubes, tags: [object],
     descriptions: [any non green cubes, every cube that is not green]}
structures:
  - name: scan_and_pick
    template: "G((scan U !a) & F a)"
    fill: [{a: object}]
