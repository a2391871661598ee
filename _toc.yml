# Table of contents: the chapters follow the order of the paper.  Only the chapters are numbered (numbered: 1), so
# that no number of the book stands before the name of a statement of the paper ("5.1. Lemma 5.2").  Figures are
# "Book figure <chapter>.<k>" (_config.yml).
format: jb-book
root: book/intro
parts:
  - caption: Polygons (Sections 2 and 3)
    numbered: 1
    chapters:
      - file: book/polygons
  - caption: Solitons (Sections 4 and 7)
    numbered: 1
    chapters:
      - file: book/self_intersection
      - file: book/convergence
      - file: book/open_curves
  - caption: Hamiltonian perspective (Section 5)
    numbered: 1
    chapters:
      - file: book/hamiltonian
  - caption: Landmark spaces (Section 6)
    numbered: 1
    chapters:
      - file: book/kernels
      - file: book/lddmm
  - caption: Beyond the paper (Section 1)
    numbered: 1
    chapters:
      - file: book/elastic_family
  - caption: Shape analysis (beyond the paper)
    numbered: 1
    chapters:
      - file: book/distances
      - file: book/shape_space
      - file: book/cells
  - caption: Verification
    numbered: 1
    chapters:
      - file: book/errata
      - file: book/ledger
  - caption: Reference
    chapters:
      - file: book/references
      - file: book/api
        sections:
          - file: book/api/core
          - file: book/api/planar
          - file: book/api/shapes
          - file: book/api/examples
          - file: book/api/plotting
          - file: book/api/verification
