//! The DDS side: a ROS 2 participant on its domain, a node of its name and namespace, and
//! topics with ROS 2's names, DDS type names and QoS: sensor data (best effort, the newest
//! sample) for odometry and poses, reliable for commands, with a publish that never waits.

use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher, QosProfile,
    Subscription,
};
use waylay_ros_msgs::RosMessage;

/// Where the node lives on the ROS 2 graph.
#[derive(Clone, Debug)]
pub struct Place {
    /// The DDS domain (`ROS_DOMAIN_ID`).
    pub domain: u16,
    /// The node's name.
    pub name: String,
    /// The node's namespace (`/` at the root).
    pub namespace: String,
}

/// Best effort, volatile, the last 5 samples: ROS 2's `SensorDataQoS`, which also hears a
/// reliable publisher.
pub const SENSOR_DATA: QosProfile = QosProfile::subscription_default()
    .reliability(Reliability::BestEffort)
    .durability(Durability::Volatile)
    .history(History::KeepLast { depth: 5 });

/// Reliable, volatile, the last 10 samples; a full send window fails the publish at once
/// rather than blocking the control loop.
pub const COMMANDS: QosProfile = QosProfile::publisher_default()
    .reliability(Reliability::Reliable { when_full: WhenFull::Fail })
    .durability(Durability::Volatile)
    .history(History::KeepLast { depth: 10 });

/// A node at `place`.
pub fn node(place: &Place) -> Result<Node, String> {
    let context = Context::with_options(ContextOptions::new().domain_id(place.domain))
        .map_err(|e| format!("cannot join DDS domain {}: {e:?}", place.domain))?;
    let name = NodeName::new(&place.namespace, &place.name)
        .map_err(|e| format!("node name {:?} in namespace {:?}: {e:?}", place.name, place.namespace))?;
    context.new_node(name, NodeOptions::new()).map_err(|e| format!("cannot create the node: {e:?}"))
}

/// A topic name as ROS 2 writes it: absolute (`/odom`, `/target/odom`), or relative to the
/// node's namespace (`odom`).
pub fn topic_name(topic: &str, namespace: &str) -> Result<Name, String> {
    let full = if topic.starts_with('/') {
        topic.to_owned()
    } else {
        format!("{}/{topic}", namespace.trim_end_matches('/'))
    };
    let (space, base) = full.rsplit_once('/').ok_or_else(|| format!("topic {topic:?}: not a topic name"))?;
    let space = if space.is_empty() { "/" } else { space };
    Name::new(space, base).map_err(|e| format!("topic {topic:?}: not a ROS 2 topic name ({e:?})"))
}

fn topic<M: RosMessage>(
    node: &mut Node,
    name: &str,
    ns: &str,
    qos: &QosProfile,
) -> Result<ros2_client::dds::rustdds::Topic, String> {
    let type_name = MessageTypeName::new(M::PACKAGE, M::NAME);
    node.create_topic(&topic_name(name, ns)?, type_name, qos).map_err(|e| format!("topic {name}: {e:?}"))
}

/// A subscription to `name` with `qos` ([`SENSOR_DATA`] for what a robot measures,
/// [`COMMANDS`] for what it is told).
pub fn subscribe<M: RosMessage>(
    node: &mut Node,
    name: &str,
    ns: &str,
    qos: QosProfile,
) -> Result<Subscription<M>, String> {
    let t = topic::<M>(node, name, ns, &qos)?;
    node.create_subscription(&t, Some(qos)).map_err(|e| format!("subscribing to {name}: {e:?}"))
}

/// A publisher on `name` with `qos`.
pub fn publish<M: RosMessage>(
    node: &mut Node,
    name: &str,
    ns: &str,
    qos: QosProfile,
) -> Result<Publisher<M>, String> {
    let t = topic::<M>(node, name, ns, &qos)?;
    node.create_publisher(&t, Some(qos)).map_err(|e| format!("publishing on {name}: {e:?}"))
}

/// Everything waiting on `sub`, oldest first, without waiting; a sample that cannot be read
/// (malformed bytes) is counted in `malformed` and skipped.
pub fn drain<M: RosMessage>(sub: &Subscription<M>, malformed: &mut u64) -> Vec<M> {
    let mut got = Vec::new();
    // A bounded number of reads a tick: a flood cannot hold the control loop.
    for _ in 0..256 {
        match sub.take() {
            Ok(Some((m, _))) => got.push(m),
            Ok(None) => break,
            Err(_) => *malformed += 1,
        }
    }
    got
}
