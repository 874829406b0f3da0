//! The learning agent's parts that do not depend on the network: the
//! prioritized sequence replay ([`replay`]) and the adaptive exploration
//! schedules and action selection ([`explore`]). The GundamQ network and its
//! trainer build on these.

pub mod explore;
pub mod network;
pub mod replay;
