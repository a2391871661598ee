# The paper's printed numbers by LaTeX label (arXiv 1702.04344).  Readers hold the PDF, which
# shows numbers; the book and the docstrings cite these.  Every theorem-like environment shares
# the subsection counter, so numbers run section.k; appendix sections are lettered; figures run 1-4.
# tests/test_ledger.py checks this table against the LaTeX source where ../shared/paper is present.
labels:
  sec:m: Section 2
  def:m:lipschitz: Definition 2.1
  thm:m:manifold: Theorem 2.2
  def:m:metric: Definition 2.4
  lem:m:smooth: Lemma 2.5
  lem:m:Ds: Lemma 2.7
  thm:m:geo: Theorem 2.8
  thm:m:exp: Theorem 2.9
  sec:p: Section 3
  def:p:piecewise: Definition 3.1
  lem:p:Ds: Lemma 3.2
  def:p:coordinates: Definition 3.3
  lem:p:Ds2: Lemma 3.4
  thm:p:metric: Theorem 3.5
  sec:s: Section 4
  thm:s:totally: Theorem 4.1
  rem:totallygeodesic: Remark 4.2
  def:s:soliton: Definition 4.5
  lem:s:mom: Lemma 4.6
  cor:s:soliton: Corollary 4.7
  thm:g:geo: Theorem 4.8
  ex:selfintersection: Example 4.9
  fig:selfintersection: Figure 1
  fig:selfintersection4: Figure 2
  sec:h: Section 5
  def:h:hamiltonian: Definition 5.1
  lem:h:pseudo: Lemma 5.2
  lem:h:extended_cometric: Lemma 5.4
  sec:l: Section 6
  fig:kernels3: Figure 3
  lem:l:cometrics: Lemma 6.3
  rem:l:interpretation: Remark 6.4
  fig:lddmm1: Figure 4
  sec:basic: Section 7
  lem:basic: Lemma 7.1
  sec:a: Section A
  res:a:smooth: Result A.1
  lem:a:smooth1: Lemma A.2
  lem:a:smooth2: Lemma A.3
  cor:a:smooth: Corollary A.4
  lem:a:frechet: Lemma A.5
  cor:a:frechet: Corollary A.6
  sec:b: Section B
  lem:b:mom: Lemma B.1
  lem:b:cometric: Lemma B.2
# Parts of a theorem that carry labels of their own.
parts:
  thm:p:mom: Theorem 3.5
  thm:p:cometric: Theorem 3.5
