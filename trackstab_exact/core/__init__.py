"""The numerical core shared by every stage: one of each building block.

=========================  =====================================================================
module                     job
=========================  =====================================================================
:mod:`.numbers`            exact conversion of user input (Fraction, fmpq, arb, acb), the
                           imaginary unit per number type
:mod:`.precision`          the digits→bits rule, the precision cap, ``workprec`` and the one
                           "raise the precision and retry" helper :func:`~.precision.escalate`
:mod:`.checks`             argument checks: params, digits, positive numbers, α
:mod:`.polyroots`          Horner (ascending coefficients, batched) and the batched
                           companion-matrix root finder with Newton polish
:mod:`.fourier_sums`       trigonometric sums Σ c_k e^{ik δ t} on a uniform frequency grid:
                           direct, or on a uniform t grid by the chirp-z transform (FFTs),
                           each with its rounding bound
=========================  =====================================================================

Data flows one way: params → generated → core → stages; nothing here imports a stage (the
checks call :mod:`trackstab_exact.guards`, which imports the resonance stage lazily).
"""
