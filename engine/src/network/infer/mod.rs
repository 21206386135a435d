//! Inference: a trained [`Net`] folded into its backend-neutral description ([`HostNet`],
//! batch norm merged into the convolutions) and run by one of two peer backends, picked by
//! device (KataGo's `nninterface.h`):
//!
//! - `cpu`: rzero's own kernels, the folded weights packed once for them (the CPU device);
//! - `tensors`: the folded net as a Burn tensor program on the device the weights live on
//!   (every other device: wgpu, CUDA, ROCm).
//!
//! [`InferenceNet`] dispatches to them. The auxiliary heads, which only analysis asks for,
//! always run as the tensor program (on the CPU through Burn's `flex` backend), so the kernels
//! stay the output heads' and the search's.

mod cpu;
mod tensors;

use std::sync::Arc;

use burn::tensor::Device;

use self::cpu::CpuNet;
pub use self::cpu::Isa;
use self::tensors::TensorNet;
use super::config::NetConfig;
use super::desc::HostNet;
use super::device::is_cpu;
use super::model::Net;
use crate::evaluators::AuxiliaryHeads;

/// The network in inference form (eval-mode batch norm folded in), on one backend. Cheap to
/// clone: the weights are shared.
#[derive(Clone, Debug)]
pub struct InferenceNet {
    config: NetConfig,
    device: Device,
    backend: Backend,
    /// The tensor program that runs the auxiliary heads, where the net has any.
    auxiliary: Option<Arc<TensorNet>>,
}

/// The backend that runs the output heads.
#[derive(Clone, Debug)]
enum Backend {
    /// rzero's CPU kernels.
    Cpu(Arc<CpuNet>),
    /// The Burn tensor program, on the weights' device.
    Tensors(Arc<TensorNet>),
}

impl InferenceNet {
    /// Folds `net` (in any mode: its running statistics are used) onto `device`: the CPU kernels
    /// for the CPU device, the tensor program elsewhere.
    pub fn from_net(net: &Net, device: &Device) -> InferenceNet {
        if is_cpu(device) {
            InferenceNet::on_cpu(net, Isa::detect())
        } else {
            InferenceNet::tensor_program(net, device)
        }
    }

    /// Folds `net` into a tensor program on `device`, whatever the device (the form every
    /// non-CPU device runs; on the CPU, a baseline for the kernels).
    pub fn tensor_program(net: &Net, device: &Device) -> InferenceNet {
        let program = Arc::new(TensorNet::new(&HostNet::fold(net), device));
        InferenceNet {
            config: net.config,
            device: device.clone(),
            auxiliary: net
                .config
                .size
                .has_auxiliary_heads()
                .then(|| program.clone()),
            backend: Backend::Tensors(program),
        }
    }

    /// Folds `net` for the CPU kernels of `isa`, which must be one of [`Isa::available`] (the
    /// default is the best, [`Isa::detect`]; benchmarks compare the others).
    pub fn on_cpu(net: &Net, isa: Isa) -> InferenceNet {
        assert!(
            Isa::available().contains(&isa),
            "this CPU cannot run the {isa:?} kernels"
        );
        let host = HostNet::fold(net);
        let auxiliary = (net.config.size.has_auxiliary_heads())
            .then(|| Arc::new(TensorNet::new(&host, &Device::flex())));
        InferenceNet {
            config: net.config,
            device: Device::flex(),
            auxiliary,
            backend: Backend::Cpu(Arc::new(CpuNet::with_isa(&host, isa))),
        }
    }

    /// The architecture.
    pub fn config(&self) -> &NetConfig {
        &self.config
    }

    /// The device the weights live on.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Runs `n` encoded positions (`inputs.len() == n * planes * H * W`, each laid out as
    /// [`crate::Game::encode`] writes it) and returns the logits (`n * A`, row-major) and values
    /// (`n`) on the host.
    pub fn predict(&self, inputs: &[f32], n: usize) -> (Vec<f32>, Vec<f32>) {
        match &self.backend {
            Backend::Cpu(cpu) => {
                let (mut logits, mut values) = self.outputs(n);
                cpu.predict_into(inputs, n, &mut logits, &mut values);
                (logits, values)
            }
            Backend::Tensors(t) => t.predict(inputs, n, &self.device),
        }
    }

    /// [`InferenceNet::predict`] with the batch split over up to `threads` threads (the rayon
    /// pool's, which keep their buffers between calls), each running its share through the
    /// network. A device other than the CPU takes the batch whole.
    pub fn predict_threads(
        &self,
        inputs: &[f32],
        n: usize,
        threads: usize,
    ) -> (Vec<f32>, Vec<f32>) {
        let threads = threads.clamp(1, n.max(1));
        if threads == 1 || !is_cpu(&self.device) {
            return self.predict(inputs, n);
        }
        let (len, a) = (self.config.input.len(), self.config.num_actions);
        let (mut logits, mut values) = self.outputs(n);
        let per = n.div_ceil(threads);
        let parts = inputs[..n * len]
            .chunks(per * len)
            .zip(logits.chunks_mut(per * a))
            .zip(values.chunks_mut(per));
        rayon::scope(|scope| {
            for ((input, logits), values) in parts {
                scope.spawn(move |_| {
                    let (l, v) = self.predict(input, values.len());
                    logits.copy_from_slice(&l);
                    values.copy_from_slice(&v);
                });
            }
        });
        (logits, values)
    }

    /// The auxiliary heads' predictions for `n` encoded positions (laid out as for
    /// [`InferenceNet::predict`]), the score in points; `None` for a net without those heads.
    pub fn auxiliary_heads(&self, inputs: &[f32], n: usize) -> Option<Vec<AuxiliaryHeads>> {
        let program = self.auxiliary.as_ref()?;
        let device = match &self.backend {
            Backend::Cpu(_) => Device::flex(),
            Backend::Tensors(_) => self.device.clone(),
        };
        Some(program.auxiliary_heads(inputs, n, &device))
    }

    fn outputs(&self, n: usize) -> (Vec<f32>, Vec<f32>) {
        (vec![0.0; n * self.config.num_actions], vec![0.0; n])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::Shape;
    use burn::module::Module;

    use crate::network::layers::{Taps, host_vec, input_rows};
    use crate::network::{NetSize, TrainConfig, Trainer};

    /// A net of `size` for `input` with a few training steps behind it, so batch norm's running
    /// statistics are not the identity.
    fn trained(input: Shape, actions: usize, size: NetSize) -> Net {
        let config = NetConfig {
            input,
            num_actions: actions,
            size,
        };
        let mut trainer = Trainer::new(config, TrainConfig::default(), 3).expect("valid");
        let n = 32;
        let inputs: Vec<f32> = (0..n * input.len())
            .map(|i| ((i * 7 + i / 5) % 3 == 0) as u8 as f32)
            .collect();
        let batch = crate::network::Batch {
            inputs,
            policy: (0..n * actions)
                .map(|i| if i % actions == 0 { 1.0 } else { 0.0 })
                .collect(),
            value: (0..n).map(|i| (i % 3) as f32 - 1.0).collect(),
            mask: vec![true; n * actions],
            ..Default::default()
        };
        for _ in 0..3 {
            trainer.step(&batch).expect("finite");
        }
        trainer.net().valid()
    }

    #[test]
    fn every_backend_matches_the_plain_net() {
        let shape = |planes, height, width| Shape {
            planes,
            height,
            width,
        };
        let mut odd = NetSize::new(2, 40);
        (odd.policy_channels, odd.value_channels, odd.value_hidden) = (3, 5, 20);
        let pooled = |blocks, channels| NetSize {
            global_pooling: true,
            ..NetSize::new(blocks, channels)
        };
        let nets = [
            (shape(2, 6, 7), 7, NetSize::new(2, 64)),
            (shape(17, 9, 9), 82, NetSize::new(1, 64)),
            (shape(2, 3, 3), 9, NetSize::new(2, 32)),
            (shape(3, 5, 4), 11, odd),
            (shape(17, 7, 7), 50, pooled(4, 32)),
            (shape(3, 5, 4), 11, pooled(2, 40)),
        ];
        for (input, actions, size) in nets {
            let net = trained(input, actions, size);
            let n = 70;
            let inputs: Vec<f32> = (0..n * input.len())
                .map(|i| ((i * 13 + i / 7) % 4 == 0) as u8 as f32)
                .collect();
            let (want_p, want_v) = net.predict(&inputs, n);
            let mut backends: Vec<InferenceNet> = Isa::available()
                .into_iter()
                .map(|isa| InferenceNet::on_cpu(&net, isa))
                .collect();
            backends.push(InferenceNet::tensor_program(&net, &Device::flex()));
            for backend in backends {
                for threads in [1, 3] {
                    let (p, v) = backend.predict_threads(&inputs, n, threads);
                    let close = |a: &[f32], b: &[f32]| {
                        a.iter()
                            .zip(b)
                            .all(|(x, y)| (x - y).abs() < 1e-4 * (1.0 + y.abs()))
                    };
                    assert_eq!((p.len(), v.len()), (want_p.len(), want_v.len()));
                    assert!(
                        close(&p, &want_p) && close(&v, &want_v),
                        "{input:?} {size:?} {:?}",
                        backend.backend
                    );
                }
            }
        }
    }

    #[test]
    fn the_auxiliary_heads_match_the_plain_net_and_are_absent_without_them() {
        let input = Shape {
            planes: 3,
            height: 5,
            width: 5,
        };
        let size = NetSize {
            ownership: true,
            score: true,
            ..NetSize::new(1, 16)
        };
        let config = NetConfig {
            input,
            num_actions: 26,
            size,
        };
        let net = Net::new(&config, 7, &Device::flex());
        let n = 3;
        let inputs: Vec<f32> = (0..n * input.len())
            .map(|i| ((i * 5 + i / 3) % 3 == 0) as u8 as f32)
            .collect();
        let device = Device::flex();
        let taps = Taps::new(n, &config, &device);
        let want = net.forward(input_rows(&inputs, n, input, &device), &taps);
        let (owners, scores) = (
            host_vec(want.ownership.unwrap()),
            host_vec(want.score.unwrap()),
        );
        let backends = [
            InferenceNet::from_net(&net, &device),
            InferenceNet::tensor_program(&net, &device),
        ];
        for backend in backends {
            let heads = (backend.auxiliary_heads(&inputs, n)).expect("the net has auxiliary heads");
            assert_eq!(heads.len(), n);
            for (i, h) in heads.iter().enumerate() {
                let ownership = h.ownership.as_ref().expect("an ownership head");
                for (got, want) in ownership.iter().zip(&owners[i * 25..(i + 1) * 25]) {
                    assert!((got - want).abs() < 1e-4, "{got} vs {want}");
                }
                let score = h.score.expect("a score head");
                assert!(
                    (score - 25.0 * scores[i]).abs() < 1e-3,
                    "{score} vs {}",
                    scores[i]
                );
            }
        }
        let plain = Net::new(
            &NetConfig {
                size: NetSize::new(1, 16),
                ..config
            },
            7,
            &device,
        );
        assert!(
            InferenceNet::from_net(&plain, &device)
                .auxiliary_heads(&inputs, n)
                .is_none()
        );
    }
}
