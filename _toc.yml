# Table of contents: the chapters follow the order of the paper.
format: jb-book
root: book/intro
parts:
  - caption: Solitons (Section 4)
    chapters:
      - file: book/self_intersection
  - caption: Reference
    chapters:
      - file: book/api
