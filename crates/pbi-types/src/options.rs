//! What every model records and how: the output grid, the response point, the channels and
//! the walkers' weight.

use crate::error::ModelError;
use crate::response::Channel;
use pbi_param::{non_negative, positive};

/// The options every model reads (PBI, moving force, moving oscillator), so that their records
/// are on the same grid and their outputs mean the same.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputOptions {
    /// Output sample rate \[Hz\] (default 1024, as in the experiment).
    pub sample_rate_hz: f64,
    /// Free vibration after the last walker leaves \[s\] (default 10).
    pub free_vibration_s: f64,
    /// Response point \[m\] from x = 0 (default: midspan of the first span).
    pub response_position_m: Option<f64>,
    /// Include the walkers' weight m_p g (default false, as in the paper).
    pub include_weight: bool,
    /// Gravitational acceleration g \[m/s²\] (default 9.80665).
    pub gravity_m_s2: f64,
    /// Channels to output (default: the response acceleration, and each walker's contact force
    /// and, in the models with a body, its body acceleration).
    pub channels: Option<Vec<Channel>>,
}

impl Default for OutputOptions {
    fn default() -> Self {
        OutputOptions {
            sample_rate_hz: 1024.0,
            free_vibration_s: 10.0,
            response_position_m: None,
            include_weight: false,
            gravity_m_s2: 9.80665,
            channels: None,
        }
    }
}

impl OutputOptions {
    /// Checks the sample rate, the free vibration and gravity (keys as in a scenario file).
    pub fn check(&self) -> Result<(), ModelError> {
        positive("output.sample_rate_hz", self.sample_rate_hz)?;
        non_negative("output.free_vibration_s", self.free_vibration_s)?;
        positive("gravity_m_s2", self.gravity_m_s2)?;
        Ok(())
    }

    /// The channels of a run of `walkers` walkers: those asked for, or the defaults (the
    /// response acceleration, then per walker its contact force and, when the model has a
    /// body (`with_body`), its body acceleration).
    pub fn channels(&self, walkers: usize, with_body: bool) -> Vec<Channel> {
        self.channels.clone().unwrap_or_else(|| {
            let mut c = vec![Channel::ResponseAccel];
            for w in 0..walkers {
                c.push(Channel::ContactForce(w));
                if with_body {
                    c.push(Channel::BodyAccel(w));
                }
            }
            c
        })
    }
}
