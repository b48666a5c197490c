"""Certified forward kinematics of the 2-UPS/PS+RPS module: every real assembly mode, proven.

``module_fk_all(..., certify=True)`` (:func:`.driver.certify_modules`): the FK polynomial in
w = (Z/L)**2 exactly from the float inputs (:mod:`.exact`), proven enclosures of all its roots
(:mod:`.roots`), the modes of the real roots in ball arithmetic (:mod:`.modes`; r1 = r3 in
:mod:`.degenerate`), the result (:mod:`.result`).  Needs python-flint (extra ``certify``),
imported on first use (:mod:`._flint`).  What is proven and how: docs/certification.md.
"""
