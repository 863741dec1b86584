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
=========================  =====================================================================

Data flows one way: params → generated → core → stages; nothing here imports a stage (the
checks call :mod:`trackstab_exact.guards`, which imports the resonance stage lazily).
"""
