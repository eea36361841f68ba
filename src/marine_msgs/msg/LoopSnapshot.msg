# One node's loop at a cut of the lockstep graph (marine_common/snapshot.py, docs/consequence.md):
# every number and text its next step depends on, so that a bag holds what a consequence
# analysis needs to run the graph's future again offline.

std_msgs/Header header      # stamp: the step the cut follows (the loop has taken all of it, none of the next)
string node                 # marine_sim, ship_controller or thrust_allocator
string vessel_hash          # SHA-256 (16 hex digits) of the vessel file the loop was built from; "" none
string parameters_json      # the parameters in force, a JSON object as the node's YAML file takes them

# The state's leaves, in order. Leaf i has kinds[i] and dims[i] axes (0 for a scalar); its shape is the
# next dims[i] entries of shape; its numbers are the next product-of-shape entries of floats (FLOAT,
# and COMPLEX as real and imaginary parts in turn) or integers (INT, BOOL); a TEXT leaf is the next
# entry of texts, and so is a BIGINT leaf (an integer outside int64, a generator's 128-bit state, as its
# decimal digits); a NONE leaf has nothing.
uint8 NONE=0
uint8 BOOL=1
uint8 INT=2
uint8 FLOAT=3
uint8 TEXT=4
uint8 COMPLEX=5
uint8 BIGINT=6
string[] names
uint8[] kinds
uint8[] dims
uint32[] shape
float64[] floats
int64[] integers
string[] texts
