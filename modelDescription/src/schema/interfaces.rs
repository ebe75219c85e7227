//! `<ModelExchange>` and `<CoSimulation>`: the two interfaces of a model description and
//! their capability flags, with accessors giving the XSD's defaults.

use serde::{Deserialize, Serialize};

/// `<ModelExchange>`: the Model Exchange interface and its capability flags.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelExchange {
    /// `modelIdentifier`.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<bool>,
    /// `completedIntegratorStepNotNeeded`.
    #[serde(
        rename = "@completedIntegratorStepNotNeeded",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub completed_integrator_step_not_needed: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
}

/// `<CoSimulation>`: the Co-Simulation interface and its capability flags.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoSimulation {
    /// `modelIdentifier`.
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    /// `needsExecutionTool`.
    #[serde(
        rename = "@needsExecutionTool",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub needs_execution_tool: Option<bool>,
    /// `canHandleVariableCommunicationStepSize`.
    #[serde(
        rename = "@canHandleVariableCommunicationStepSize",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_handle_variable_communication_step_size: Option<bool>,
    /// `canInterpolateInputs`.
    #[serde(
        rename = "@canInterpolateInputs",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_interpolate_inputs: Option<bool>,
    /// `maxOutputDerivativeOrder`.
    #[serde(
        rename = "@maxOutputDerivativeOrder",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub max_output_derivative_order: Option<u32>,
    /// `canRunAsynchronuously` (spelled so in the FMI 2.0 XSD).
    #[serde(
        rename = "@canRunAsynchronuously",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_run_asynchronuously: Option<bool>,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    #[serde(
        rename = "@canBeInstantiatedOnlyOncePerProcess",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_be_instantiated_only_once_per_process: Option<bool>,
    /// `canNotUseMemoryManagementFunctions`.
    #[serde(
        rename = "@canNotUseMemoryManagementFunctions",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_not_use_memory_management_functions: Option<bool>,
    /// `canGetAndSetFMUstate`.
    #[serde(
        rename = "@canGetAndSetFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_get_and_set_fmu_state: Option<bool>,
    /// `canSerializeFMUstate`.
    #[serde(
        rename = "@canSerializeFMUstate",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub can_serialize_fmu_state: Option<bool>,
    /// `providesDirectionalDerivative`.
    #[serde(
        rename = "@providesDirectionalDerivative",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub provides_directional_derivative: Option<bool>,
}

/// Accessors of capability flags with the XSD's default, `false` where the attribute is absent.
macro_rules! capability_flags {
    ($ty:ident: $($flag:ident),+ $(,)?) => {
        impl $ty {
            $(
                #[doc = concat!("`", stringify!($flag), "` with the XSD's default (`false` if absent).")]
                pub fn $flag(&self) -> bool {
                    self.$flag.unwrap_or(false)
                }
            )+
        }
    };
}

capability_flags!(CoSimulation:
    needs_execution_tool,
    can_handle_variable_communication_step_size,
    can_interpolate_inputs,
    can_run_asynchronuously,
    can_be_instantiated_only_once_per_process,
    can_not_use_memory_management_functions,
    can_get_and_set_fmu_state,
    can_serialize_fmu_state,
    provides_directional_derivative,
);

capability_flags!(ModelExchange:
    needs_execution_tool,
    completed_integrator_step_not_needed,
    can_be_instantiated_only_once_per_process,
    can_not_use_memory_management_functions,
    can_get_and_set_fmu_state,
    can_serialize_fmu_state,
    provides_directional_derivative,
);

impl CoSimulation {
    /// `maxOutputDerivativeOrder` with the XSD's default (0 if absent).
    pub fn max_output_derivative_order(&self) -> u32 {
        self.max_output_derivative_order.unwrap_or(0)
    }
}
