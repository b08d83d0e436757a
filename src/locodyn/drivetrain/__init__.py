"""Drive train: rigid gear (rigid.py) and the flexible hybrid finite-element model.

Flexible model (Duda 2013, section 2): description (TOML) → assembly (M, B, K) → modal analysis,
reduced modal model for the coupled simulation (tooth friction, backlash, time-varying mesh
stiffness), the paper's one-way method and steady running for the mesh excitation. Names are
loaded on first use, so importing the rigid gear stays light.
"""

_EXPORTS = {
    "load_description": "description",
    "builtin_drivetrains": "description",
    "Description": "description",
    "build_model": "assembly",
    "DrivetrainModel": "assembly",
    "modal_analysis": "modal",
    "ModalResult": "modal",
    "format_modes_table": "modal",
    "reduce": "reduction",
    "ReducedDrivetrain": "reduction",
    "reduced_drivetrain_rhs": "reduced_rhs",
    "reduced_drivetrain_outputs": "reduced_rhs",
    "reduced_drivetrain_output": "reduced_rhs",
    "reduced_drivetrain_derivative": "reduced_rhs",
    "reduced_drivetrain_loss_power": "reduced_rhs",
    "reduced_drivetrain_energy": "reduced_rhs",
    "packed_offsets": "reduced_rhs",
    "gear_mesh_force": "mesh_force",
    "mesh_friction_torques": "mesh_friction",
    "mesh_stiffness_at": "mesh_stiffness",
    "involute_contact_ratio": "mesh_stiffness",
    "steady_running_response": "excitation",
    "order_amplitude": "excitation",
    "one_way_response": "one_way",
    "OneWayWarning": "one_way",
    "ResultsFileError": "one_way",
    "plot_mode_shapes": "plots",
    "plot_pair_torques": "plots",
    "plot_mesh_force_spectrum": "plots",
    "amplitude_spectrum": "plots",
    "DescriptionError": "errors",
    "check_description": "check",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        from importlib import import_module

        return getattr(import_module(f"{__name__}.{_EXPORTS[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
