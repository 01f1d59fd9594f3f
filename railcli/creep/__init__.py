"""Wheel/rail creep: Hertz contact, Kalker's linear coefficients, saturation laws, FASTSIM.

Public entry points: :func:`railcli.creep.laws.creep_forces`,
:func:`railcli.creep.hertz.hertz_contact`, :func:`railcli.creep.kalker.creep_coefficients`,
:func:`railcli.creep.coefficients.coefficients_from_case`.
"""
