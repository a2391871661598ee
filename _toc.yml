# Table of contents: the chapters follow the order of the paper.
format: jb-book
root: book/intro
parts:
  - caption: Reference
    chapters:
      - file: book/api
