//! Where the network runs: the device a person names (`--device`, a run's `run.device`) and the
//! Burn [`Device`] it opens.
//!
//! `cpu` is Burn's Flex backend, where inference runs rzero's own kernels ([`super::infer`]).
//! The others are Burn's CubeCL backends, each compiled in by the Cargo feature of its name
//! (`wgpu` brings `wgpu` and `vulkan`), all off by default: a name is always understood, and
//! opening a device the binary was built without says which feature it needs.
//!
//! Nothing about the device is saved with a network: checkpoints are host data, loaded onto
//! whichever device the reader opens.

use std::fmt;
use std::str::FromStr;

use burn::tensor::Device;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The accepted names, written once for both texts below.
macro_rules! names {
    () => {
        "cpu, wgpu, vulkan, cuda[:N] or rocm[:N]"
    };
}

/// The accepted names, for errors.
pub const DEVICE_NAMES: &str = names!();

/// The `--device` flag's help, the same in every binary.
pub const DEVICE_HELP: &str = concat!(
    "Where the network runs: ",
    names!(),
    " (default cpu); a GPU needs a binary built with its feature (--features wgpu, cuda or rocm)"
);

/// A device as a person names it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum DeviceChoice {
    /// The CPU: Burn's Flex backend, with rzero's kernels for inference.
    #[default]
    Cpu,
    /// wgpu's choice of adapter (a high-power GPU first) and graphics API: Vulkan, Metal or
    /// DX12 (feature `wgpu`).
    Wgpu,
    /// wgpu's choice of adapter on Vulkan only (feature `wgpu`).
    Vulkan,
    /// The CUDA GPU of this index (feature `cuda`).
    Cuda(usize),
    /// The ROCm (HIP) GPU of this index (feature `rocm`).
    Rocm(usize),
}

/// Why a device cannot be used; one line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DeviceError {
    /// The name is none of [`DEVICE_NAMES`].
    #[error("unknown device '{0}': expected {DEVICE_NAMES}")]
    Unknown(String),
    /// The backend was not compiled into this binary.
    #[error("device {device} is not in this build: rebuild with `--features {feature}`")]
    NotBuilt {
        /// The device asked for.
        device: DeviceChoice,
        /// The Cargo feature that brings its backend.
        feature: &'static str,
    },
    /// The backend is built in but finds no such device on this machine.
    #[error("no {device} device: {reason}")]
    Unavailable {
        /// The device asked for.
        device: DeviceChoice,
        /// What the backend found instead.
        reason: String,
    },
}

impl DeviceChoice {
    /// The Cargo feature that compiles this device's backend in (`None` for the CPU).
    pub fn feature(self) -> Option<&'static str> {
        match self {
            DeviceChoice::Cpu => None,
            DeviceChoice::Wgpu | DeviceChoice::Vulkan => Some("wgpu"),
            DeviceChoice::Cuda(_) => Some("cuda"),
            DeviceChoice::Rocm(_) => Some("rocm"),
        }
    }

    /// Whether this binary was built with the device's backend.
    pub fn is_built(self) -> bool {
        match self {
            DeviceChoice::Cpu => true,
            DeviceChoice::Wgpu | DeviceChoice::Vulkan => cfg!(feature = "wgpu"),
            DeviceChoice::Cuda(_) => cfg!(feature = "cuda"),
            DeviceChoice::Rocm(_) => cfg!(feature = "rocm"),
        }
    }

    /// Opens the device (without autodiff), failing if the backend is not built in or finds no
    /// such device. Opening the same choice twice gives the same device.
    pub fn open(self) -> Result<Device, DeviceError> {
        match self {
            DeviceChoice::Cpu => Ok(Device::flex()),
            #[cfg(feature = "wgpu")]
            DeviceChoice::Wgpu => cube::wgpu(),
            #[cfg(feature = "wgpu")]
            DeviceChoice::Vulkan => cube::vulkan(),
            #[cfg(feature = "cuda")]
            DeviceChoice::Cuda(index) => {
                cube::indexed(self, burn::tensor::DeviceType::Cuda, index, Device::cuda)
            }
            #[cfg(feature = "rocm")]
            DeviceChoice::Rocm(index) => {
                cube::indexed(self, burn::tensor::DeviceType::Rocm, index, Device::rocm)
            }
            // The backends this build left out.
            #[allow(unreachable_patterns)]
            _ => Err(DeviceError::NotBuilt {
                device: self,
                feature: self.feature().unwrap_or_default(),
            }),
        }
    }
}

/// Keeps Burn's own default device on the CPU unless `BURN_DEVICE` names another. rzero names
/// its devices itself; Burn picks one only to load optimizer state (then moved to the training
/// device at the next step), and in a GPU build its pick is the GPU, which a CPU run would open
/// for nothing, or fail on where there is none.
///
/// # Safety
///
/// It sets an environment variable, so no other thread may be running: call it first in `main`.
pub unsafe fn keep_burn_default_on_cpu() {
    if std::env::var_os("BURN_DEVICE").is_none() {
        // SAFETY: the caller guarantees that no other thread reads or writes the environment.
        unsafe { std::env::set_var("BURN_DEVICE", "flex") };
    }
}

/// Whether `device` (with or without autodiff) is the CPU, where inference runs rzero's own
/// kernels and layers work in cache-sized chunks.
pub fn is_cpu(device: &Device) -> bool {
    device.clone().inner() == Device::flex()
}

impl fmt::Display for DeviceChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DeviceChoice::Cpu => f.write_str("cpu"),
            DeviceChoice::Wgpu => f.write_str("wgpu"),
            DeviceChoice::Vulkan => f.write_str("vulkan"),
            DeviceChoice::Cuda(i) => write!(f, "cuda:{i}"),
            DeviceChoice::Rocm(i) => write!(f, "rocm:{i}"),
        }
    }
}

impl FromStr for DeviceChoice {
    type Err = DeviceError;

    /// `cpu`, `wgpu`, `vulkan`, `cuda`, `cuda:N`, `rocm`, `rocm:N` (`cuda` is `cuda:0`).
    fn from_str(text: &str) -> Result<DeviceChoice, DeviceError> {
        let unknown = || DeviceError::Unknown(text.to_string());
        let (name, index) = match text.split_once(':') {
            Some((name, index)) => (name, Some(index.parse().map_err(|_| unknown())?)),
            None => (text, None),
        };
        let choice = match (name, index) {
            ("cpu", None) => DeviceChoice::Cpu,
            ("wgpu", None) => DeviceChoice::Wgpu,
            ("vulkan", None) => DeviceChoice::Vulkan,
            ("cuda", i) => DeviceChoice::Cuda(i.unwrap_or(0)),
            ("rocm", i) => DeviceChoice::Rocm(i.unwrap_or(0)),
            _ => return Err(unknown()),
        };
        Ok(choice)
    }
}

impl Serialize for DeviceChoice {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for DeviceChoice {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<DeviceChoice, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// The CubeCL backends' devices.
#[cfg(any(feature = "wgpu", feature = "cuda", feature = "rocm"))]
mod cube {
    use burn::tensor::{Device, DeviceType};

    use super::{DeviceChoice, DeviceError};

    /// wgpu's default adapter on its automatic graphics API. Checked by listing the adapters,
    /// then opened lazily: that device is also Burn's own default in a wgpu build, which Burn
    /// may already have opened (optimizer state loads there), and a lazy handle shares it where
    /// an explicit initialisation would be refused.
    #[cfg(feature = "wgpu")]
    pub(super) fn wgpu() -> Result<Device, DeviceError> {
        if Device::enumerate(DeviceType::Wgpu).is_empty() {
            return Err(no_adapter(DeviceChoice::Wgpu));
        }
        Ok(Device::wgpu(burn::tensor::DeviceKind::DefaultDevice))
    }

    /// wgpu's default adapter pinned to Vulkan, initialised once per process (a second
    /// initialisation of the same runtime is refused, so the first answer is kept).
    #[cfg(feature = "wgpu")]
    pub(super) fn vulkan() -> Result<Device, DeviceError> {
        use burn::tensor::wgpu::WgpuBackend;
        use std::sync::OnceLock;
        static VULKAN: OnceLock<Result<Device, DeviceError>> = OnceLock::new();
        VULKAN
            .get_or_init(|| {
                Device::wgpu_options()
                    .graphics_api(WgpuBackend::Vulkan)
                    .init()
                    .map_err(|e| DeviceError::Unavailable {
                        device: DeviceChoice::Vulkan,
                        reason: one_line(&e.to_string()),
                    })
            })
            .clone()
    }

    #[cfg(feature = "wgpu")]
    fn no_adapter(device: DeviceChoice) -> DeviceError {
        DeviceError::Unavailable {
            device,
            reason: "wgpu finds no adapter (it needs a Vulkan, Metal or DX12 driver; \
                     without a GPU on Linux, Mesa's lavapipe: mesa-vulkan-drivers)"
                .into(),
        }
    }

    /// The `index`th device of a backend whose devices are numbered (CUDA, ROCm).
    #[cfg(any(feature = "cuda", feature = "rocm"))]
    pub(super) fn indexed(
        choice: DeviceChoice,
        kind: DeviceType,
        index: usize,
        open: fn(usize) -> Device,
    ) -> Result<Device, DeviceError> {
        let count = Device::enumerate(kind).len();
        if index < count {
            return Ok(open(index));
        }
        let reason = match count {
            0 => "the driver is not installed or finds no GPU".to_string(),
            n => format!("this machine has {n} (0 to {})", n - 1),
        };
        Err(DeviceError::Unavailable {
            device: choice,
            reason,
        })
    }

    /// A backend's message on one line.
    #[cfg(feature = "wgpu")]
    fn one_line(text: &str) -> String {
        text.split_whitespace().collect::<Vec<_>>().join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let all = [
            DeviceChoice::Cpu,
            DeviceChoice::Wgpu,
            DeviceChoice::Vulkan,
            DeviceChoice::Cuda(0),
            DeviceChoice::Cuda(3),
            DeviceChoice::Rocm(1),
        ];
        for choice in all {
            assert_eq!(choice.to_string().parse(), Ok(choice));
        }
        assert_eq!("cuda".parse(), Ok(DeviceChoice::Cuda(0)));
        assert_eq!("rocm".parse(), Ok(DeviceChoice::Rocm(0)));
    }

    #[test]
    fn bad_names_are_refused_with_the_list() {
        for bad in [
            "", "gpu", "CPU", "cpu:0", "cuda:", "cuda:-1", "cuda:x", "wgpu:1",
        ] {
            let err = bad.parse::<DeviceChoice>().unwrap_err();
            assert_eq!(err, DeviceError::Unknown(bad.into()));
            assert_eq!(
                err.to_string(),
                format!("unknown device '{bad}': expected {DEVICE_NAMES}")
            );
        }
    }

    #[test]
    fn the_cpu_is_always_built_and_opens_flex() {
        let device = DeviceChoice::Cpu.open().expect("the CPU");
        assert!(is_cpu(&device) && is_cpu(&device.clone().autodiff()));
    }

    #[test]
    fn a_backend_left_out_names_its_feature() {
        let missing = [
            DeviceChoice::Wgpu,
            DeviceChoice::Vulkan,
            DeviceChoice::Cuda(0),
            DeviceChoice::Rocm(0),
        ]
        .into_iter()
        .filter(|d| !d.is_built());
        for device in missing {
            let feature = device.feature().expect("a GPU backend");
            assert_eq!(
                device.open().unwrap_err().to_string(),
                format!(
                    "device {device} is not in this build: rebuild with `--features {feature}`"
                )
            );
        }
    }

    #[test]
    fn serde_uses_the_names() {
        let json = serde_json::to_string(&DeviceChoice::Cuda(2)).unwrap();
        assert_eq!(json, "\"cuda:2\"");
        let back: DeviceChoice = serde_json::from_str(&json).unwrap();
        assert_eq!(back, DeviceChoice::Cuda(2));
        let err = serde_json::from_str::<DeviceChoice>("\"tpu\"").unwrap_err();
        assert!(err.to_string().contains("unknown device 'tpu'"), "{err}");
    }
}
